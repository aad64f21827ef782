/**
 * @file TestMeshes.h
 * @brief Meshes and deformations the core tests run their properties over.
 */
#ifndef strainmorph_TestMeshes_h
#define strainmorph_TestMeshes_h

#include "Mesh.h"

#include <random>
#include <string>
#include <vector>

namespace strainmorph::test
{
/// Kind of cells of a generated grid.
enum class CellKind
{
  Triangles,
  Quads,
  /// Alternating quads and pairs of triangles.
  Mixed
};

/// A source/target pair over one set of cells.
struct MeshPair
{
  std::string name;
  Points source;
  Points target;
  Cells cells;
};

/// nx by ny cells over [0, width] x [0, height].
struct Grid
{
  Points points;
  Cells cells;
};
Grid makeGrid(int nx, int ny, double width, double height, CellKind kind);

/// Moves interior points of grid by up to fraction of a cell size, at random (seeded).
void jitterInterior(Grid& grid, int nx, int ny, double fraction, std::mt19937& random);

/// The 1 x 8 bar (length 8 along x, y in [-1/2, 1/2]) with nx by ny cells and its image bent into
/// a half ring whose centre line keeps length 8 (the paper's Figure 2).
MeshPair bentBar(int nx, int ny, CellKind kind);

/// Applies x -> A x + b to every point.
Points affine(const Points& V, const Eigen::Matrix2d& A, const Eigen::Vector2d& b);

/// A handful of different meshes (kinds, resolutions, shapes) for property tests.
std::vector<Grid> sampleGrids();

/// Smallest signed area over the cells.
double smallestArea(const Points& V, const Cells& cells);
} // namespace strainmorph::test

#endif
