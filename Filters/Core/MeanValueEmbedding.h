/**
 * @file MeanValueEmbedding.h
 * @brief Floater's mean-value parameterization of a disk-like triangle mesh onto a regular
 * n-gon, and point location in the result.
 */
#ifndef strainmorph_MeanValueEmbedding_h
#define strainmorph_MeanValueEmbedding_h

#include "ConstrainedTriangulation.h"

#include <vector>

namespace strainmorph
{
/// Maps the mesh (V #V by 2, T #T by 3) into the unit disk: the boundary vertices boundary
/// (in counter-clockwise order, n of them) go to the corners of the regular n-gon inscribed in the
/// unit circle, boundary[k] to angle 2 pi k / n; every other vertex is the mean-value
/// combination of its neighbours (weights (tan(a/2) + tan(b/2)) / |e|, positive in the plane, so
/// the embedding is bijective). Returns #V by 2 positions in the disk.
Points meanValueEmbedding(const Points& V, const Triangles& T, const std::vector<int>& boundary);

/// Point location in a planar triangulation through a uniform grid.
class TriangleLocator
{
public:
  /// Indexes the triangles T over positions P (#P by 2).
  TriangleLocator(const Points& P, const Triangles& T);

  /// Finds a triangle containing p (within rounding) and p's barycentric coordinates in it;
  /// returns -1 when p is outside every triangle (then the nearest triangle's clamped
  /// coordinates are returned).
  int locate(const Eigen::Vector2d& p, Eigen::Vector3d& barycentric) const;

  /// The triangle the last locate() used (containing, or nearest when it returned -1).
  int lastTriangle() const { return Last; }

private:
  const Points& Positions;
  const Triangles& Faces;
  Eigen::Vector2d Low;
  Eigen::Vector2d CellSize;
  int Cells = 1;
  std::vector<std::vector<int>> Grid;
  mutable int Last = -1;
};
} // namespace strainmorph

#endif
