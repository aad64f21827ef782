#include "ReferenceGeometry.h"

#include <Eigen/LU>

#include <cmath>

namespace strainmorph
{
namespace
{
QuadraturePoint trianglePoint(const Points& X, const Cells& cells, Eigen::Index c)
{
  const Eigen::Vector2d x0 = X.row(cells(c, 0));
  Eigen::Matrix2d edges;
  edges.col(0) = X.row(cells(c, 1)).transpose() - x0;
  edges.col(1) = X.row(cells(c, 2)).transpose() - x0;
  // Barycentric coordinates N1, N2 have gradients equal to the rows of edges^-1.
  const Eigen::Matrix2d inverse = edges.inverse();
  QuadraturePoint q;
  q.weight = 0.5 * edges.determinant();
  q.shapeGradients.row(1) = inverse.row(0);
  q.shapeGradients.row(2) = inverse.row(1);
  q.shapeGradients.row(0) = -inverse.row(0) - inverse.row(1);
  return q;
}

QuadraturePoint quadPoint(const Points& X, const Cells& cells, Eigen::Index c, double xi, double eta)
{
  // Bilinear shape functions on [-1, 1]^2 with corners (-1,-1), (1,-1), (1,1), (-1,1).
  static constexpr double cornerXi[4] = { -1.0, 1.0, 1.0, -1.0 };
  static constexpr double cornerEta[4] = { -1.0, -1.0, 1.0, 1.0 };
  Eigen::Matrix<double, 4, 2> parametricGradients;
  for (int j = 0; j < 4; ++j)
  {
    parametricGradients(j, 0) = 0.25 * cornerXi[j] * (1.0 + cornerEta[j] * eta);
    parametricGradients(j, 1) = 0.25 * cornerEta[j] * (1.0 + cornerXi[j] * xi);
  }
  Eigen::Matrix2d jacobian = Eigen::Matrix2d::Zero(); // dX/d(xi, eta)
  for (int j = 0; j < 4; ++j)
  {
    jacobian += X.row(cells(c, j)).transpose() * parametricGradients.row(j);
  }
  QuadraturePoint q;
  q.weight = jacobian.determinant(); // Gauss weights are 1 for the 2-point rule
  q.shapeGradients = parametricGradients * jacobian.inverse();
  return q;
}
} // namespace

ReferenceGeometry buildReferenceGeometry(const Points& X, const Cells& cells)
{
  ReferenceGeometry geometry;
  geometry.cells = cells;
  geometry.firstPoint.reserve(cells.rows() + 1);
  // One point per triangle, four per quad: reserved exactly, as they are kept for the whole morph.
  Eigen::Index pointCount = 0;
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    pointCount += cellSize(cells, c) == 3 ? 1 : 4;
  }
  geometry.points.reserve(pointCount);
  const double g = 1.0 / std::sqrt(3.0);
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    geometry.firstPoint.push_back(static_cast<int>(geometry.points.size()));
    if (cellSize(cells, c) == 3)
    {
      geometry.points.push_back(trianglePoint(X, cells, c));
    }
    else
    {
      for (const double eta : { -g, g })
      {
        for (const double xi : { -g, g })
        {
          geometry.points.push_back(quadPoint(X, cells, c, xi, eta));
        }
      }
    }
  }
  geometry.firstPoint.push_back(static_cast<int>(geometry.points.size()));
  return geometry;
}
} // namespace strainmorph
