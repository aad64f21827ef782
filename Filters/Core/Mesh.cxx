#include "Mesh.h"

#include <algorithm>
#include <limits>

namespace strainmorph
{
double signedCellArea(const Points& V, const Cells& cells, Eigen::Index c)
{
  const int n = cellSize(cells, c);
  double twiceArea = 0.0;
  for (int k = 0; k < n; ++k)
  {
    const auto p = V.row(cells(c, k));
    const auto q = V.row(cells(c, (k + 1) % n));
    twiceArea += p(0) * q(1) - q(0) * p(1);
  }
  return 0.5 * twiceArea;
}

double minCornerArea(const Points& V, const Cells& cells, Eigen::Index c)
{
  const int n = cellSize(cells, c);
  if (n == 3)
  {
    // A triangle's three corner areas are all twice its area: one cross product.
    const Eigen::Vector2d corner = V.row(cells(c, 0));
    const Eigen::Vector2d next = V.row(cells(c, 1)).transpose() - corner;
    const Eigen::Vector2d prev = V.row(cells(c, 2)).transpose() - corner;
    return next(0) * prev(1) - next(1) * prev(0);
  }
  double smallest = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k)
  {
    const Eigen::Vector2d corner = V.row(cells(c, k));
    const Eigen::Vector2d next = V.row(cells(c, (k + 1) % n)).transpose() - corner;
    const Eigen::Vector2d prev = V.row(cells(c, (k + n - 1) % n)).transpose() - corner;
    smallest = std::min(smallest, next(0) * prev(1) - next(1) * prev(0));
  }
  return smallest;
}

Eigen::Index countInvalidCells(
  const Points& V, const Cells& cells, const Eigen::VectorXd* minimumCornerArea)
{
  Eigen::Index invalid = 0;
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    const double bound = minimumCornerArea ? (*minimumCornerArea)(c) : 0.0;
    invalid += minCornerArea(V, cells, c) > bound ? 0 : 1;
  }
  return invalid;
}

double boundingBoxDiagonal(const Points& V)
{
  if (V.rows() == 0)
  {
    return 0.0;
  }
  return (V.colwise().maxCoeff() - V.colwise().minCoeff()).norm();
}
} // namespace strainmorph
