/**
 * @file IsomorphicMesh.h
 * @brief Two triangle meshes with identical connectivity, one over each of two shapes
 * (Yan, Hu & Martin, "From objects to isomorphic meshes").
 *
 * Steps: consistent boundaries (BoundaryCorrespondence.h); interior points on a hexagonal
 * lattice; constrained Delaunay triangulation of each shape (CGAL); each hole opened into the
 * outer boundary by a cut, the same in both shapes, so that each shape is one genus-0 patch;
 * mean-value parameterization of each patch onto the same regular n-gon; the interior points of
 * both merged (closer than the merge threshold become one) and triangulated in the n-gon; the
 * triangulation mapped back to both shapes by barycentric coordinates; triangles that come back
 * inverted repaired by edge flips, else by more points and a redo; the cuts closed again; and
 * both meshes optimized together (edge flips and interior vertex moves, each kept only when
 * every triangle stays valid in both), its first pass made with and without the target's map from
 * the source relaxed towards a similarity first (MapRelaxation.h), the larger smallest angle going
 * on.
 */
#ifndef strainmorph_IsomorphicMesh_h
#define strainmorph_IsomorphicMesh_h

#include "ConstrainedTriangulation.h"
#include "Progress.h"
#include "Shape.h"

#include <vector>

namespace strainmorph
{
/// Meshing options.
struct IsomorphicMeshOptions
{
  /// Spacing of the interior points in each shape; 0 picks it so that each shape gets about as
  /// many interior points as it has boundary points, and never finer than its boundary spacing.
  /// At a requested spacing, the shapes are meshed at the automatic spacing and every triangle
  /// split into four (edge midpoints, both meshes alike) until the mean edge is within a factor
  /// sqrt(2) of the requested one (at most 6 times), which keeps each triangle's shape, then
  /// optimized again (with optimize): those are the meshes when they were split at all. When
  /// the automatic meshes are already about as fine, the shapes are also meshed directly at the
  /// spacing (boundary edges longer than it split into equal pieces in both shapes alike), and
  /// those meshes kept unless their smallest angle is clearly (1.25 times) smaller.
  double targetEdgeLength = 0.0;
  /// Interior points of the two shapes closer in the n-gon than this fraction of the local
  /// point spacing are merged into one.
  double mergeThreshold = 0.5;
  /// Improve both meshes together after meshing.
  bool optimize = true;
  /// Threads to mesh with; 0 (the default) = one per core (at most two are used). Two mesh the
  /// candidate correspondences two at a time, or, for a single candidate, run the independent
  /// steps of the two shapes (lattices, triangulations, paths, parameterizations) and the two
  /// trial optimizations at once; the meshes are the same whatever the threads.
  int threads = 0;
};

/// The two meshes and what they are made of.
struct IsomorphicMeshes
{
  /// #V by 2 positions in the source and in the target shape.
  Points source;
  Points target;
  /// #T by 3 triangles, counter-clockwise and non-degenerate in both.
  Triangles triangles;
  /// Anchor id of each vertex, or -1.
  std::vector<int> anchorIds;
  /// Patch of each triangle.
  std::vector<int> patchIds;
  int patches = 0;
  /// Input boundary points of each shape.
  int sourceBoundaryPoints = 0;
  int targetBoundaryPoints = 0;
  /// Smallest triangle angle in each mesh, in degrees.
  double sourceMinimumAngle = 0.0;
  double targetMinimumAngle = 0.0;
  /// At the automatic density, the most points the meshes aim at: twice the boundary points of
  /// both shapes (very different shapes can need more); 0 when a density was requested.
  Eigen::Index pointBudget = 0;
};

/// Builds isomorphic meshes of source and target (loops in any orientation). Every input
/// boundary point of a shape is a vertex of its mesh at its exact position. Meshes over the
/// point budget are made again with the shapes' roles exchanged (and turned back), the fewer
/// points kept unless their smallest angle is clearly (1.25 times) smaller; meshes within it but
/// sharper than 15 degrees, from the kept correspondence with the roles exchanged in it, then
/// wholly with the roles exchanged, the larger smallest angle kept unless its distortion is
/// clearly larger. At the automatic density, shapes whose points lie mostly on runs (at least
/// half of them on the segment between their kept neighbours, or, three or more in a row,
/// within 5 degrees of it seen from its nearer end) are meshed from the runs' ends first and
/// the runs' points put back, the boundary bent onto the curves: straight runs first, then
/// curved ones too where that leaves out more and the first did not reach 15 degrees. Kept
/// unless clearly sharper than the ends' meshes (else the shapes are meshed as given too, the
/// larger smallest angle within the budget kept). progress is told the fraction done after
/// each patch pair; when it returns false, meshing stops with a failure "meshing was aborted".
Status buildIsomorphicMeshes(const Shape& source, const Shape& target,
  const IsomorphicMeshOptions& options, IsomorphicMeshes& meshes,
  const ProgressCallback& progress = {});

/// Smallest angle, in degrees, over the triangles T at positions V.
double minimumAngle(const Points& V, const Triangles& T);
} // namespace strainmorph

#endif
