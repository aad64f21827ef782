#include "TestMeshes.h"

#include <cmath>
#include <limits>

namespace strainmorph::test
{
Grid makeGrid(int nx, int ny, double width, double height, CellKind kind)
{
  Grid grid;
  grid.points.resize((nx + 1) * (ny + 1), 2);
  auto id = [nx](int i, int j) { return j * (nx + 1) + i; };
  for (int j = 0; j <= ny; ++j)
  {
    for (int i = 0; i <= nx; ++i)
    {
      grid.points.row(id(i, j)) << width * i / nx, height * j / ny;
    }
  }
  std::vector<Eigen::Vector4i> cells;
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      const int a = id(i, j), b = id(i + 1, j), c = id(i + 1, j + 1), d = id(i, j + 1);
      const bool quad = kind == CellKind::Quads || (kind == CellKind::Mixed && (i + j) % 2 == 0);
      if (quad)
      {
        cells.emplace_back(a, b, c, d);
      }
      else if ((i + j) % 2 == 0)
      {
        cells.emplace_back(a, b, c, -1);
        cells.emplace_back(a, c, d, -1);
      }
      else
      {
        cells.emplace_back(a, b, d, -1);
        cells.emplace_back(b, c, d, -1);
      }
    }
  }
  grid.cells.resize(static_cast<Eigen::Index>(cells.size()), 4);
  for (size_t c = 0; c < cells.size(); ++c)
  {
    grid.cells.row(static_cast<Eigen::Index>(c)) = cells[c].transpose();
  }
  return grid;
}

void jitterInterior(Grid& grid, int nx, int ny, double fraction, std::mt19937& random)
{
  const double dx = (grid.points.col(0).maxCoeff() - grid.points.col(0).minCoeff()) / nx;
  const double dy = (grid.points.col(1).maxCoeff() - grid.points.col(1).minCoeff()) / ny;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int j = 1; j < ny; ++j)
  {
    for (int i = 1; i < nx; ++i)
    {
      grid.points.row(j * (nx + 1) + i) += Eigen::RowVector2d(fraction * dx * unit(random),
        fraction * dy * unit(random));
    }
  }
}

MeshPair bentBar(int nx, int ny, CellKind kind)
{
  constexpr double pi = 3.14159265358979323846;
  Grid grid = makeGrid(nx, ny, 8.0, 1.0, kind);
  grid.points.col(1).array() -= 0.5;
  MeshPair pair;
  pair.name = "bent bar " + std::to_string(nx) + "x" + std::to_string(ny);
  pair.source = grid.points;
  pair.cells = grid.cells;
  pair.target.resize(grid.points.rows(), 2);
  const double radius = 8.0 / pi;
  for (Eigen::Index p = 0; p < grid.points.rows(); ++p)
  {
    const double angle = pi * grid.points(p, 0) / 8.0;
    const double r = radius - grid.points(p, 1);
    pair.target.row(p) << r * std::cos(angle), r * std::sin(angle);
  }
  return pair;
}

Points affine(const Points& V, const Eigen::Matrix2d& A, const Eigen::Vector2d& b)
{
  return (V * A.transpose()).rowwise() + b.transpose();
}

std::vector<Grid> sampleGrids()
{
  std::mt19937 random(7);
  std::vector<Grid> grids;
  for (const CellKind kind : { CellKind::Triangles, CellKind::Quads, CellKind::Mixed })
  {
    grids.push_back(makeGrid(1, 1, 1.0, 1.0, kind));
    grids.push_back(makeGrid(4, 3, 2.0, 1.5, kind));
    Grid jittered = makeGrid(6, 5, 3.0, 2.0, kind);
    jitterInterior(jittered, 6, 5, 0.3, random);
    grids.push_back(jittered);
  }
  return grids;
}

double smallestArea(const Points& V, const Cells& cells)
{
  double smallest = std::numeric_limits<double>::infinity();
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    smallest = std::min(smallest, signedCellArea(V, cells, c));
  }
  return smallest;
}
} // namespace strainmorph::test
