/**
 * @file ConstrainedTriangulation.h
 * @brief Constrained Delaunay triangulation (CGAL) of a polygonal domain with given vertices.
 */
#ifndef strainmorph_ConstrainedTriangulation_h
#define strainmorph_ConstrainedTriangulation_h

#include "Mesh.h"

#include <limits>
#include <memory>
#include <utility>
#include <vector>

namespace strainmorph
{
/// Triangles, #T by 3 vertex ids, counter-clockwise.
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// Triangulates the vertices V (#V by 2, distinct) with the segments constraints (pairs of
/// vertex ids) kept as edges, and returns the triangles inside the domain the first
/// boundingCount constraints bound (the others are edges inside it): a triangle is kept when
/// reaching it from outside crosses an odd number of bounding constraints.
Triangles constrainedDelaunay(const Points& V, const std::vector<std::pair<int, int>>& constraints,
  size_t boundingCount = std::numeric_limits<size_t>::max());

/// A constrained Delaunay triangulation that grows by points: those appended to the vertices
/// are inserted into the triangulation made so far (a refinement that adds a few points per
/// round then triangulates each point once, not once per round). Its triangles are those that
/// constrainedDelaunay makes of all the vertices at once, with the same constraints, when no
/// point added lies on a bounding constraint (they may be listed in another order).
class GrowingTriangulation
{
public:
  /// Starts with the vertices V (#V by 2, distinct) and the constraints, as constrainedDelaunay.
  GrowingTriangulation(const Points& V, const std::vector<std::pair<int, int>>& constraints,
    size_t boundingCount = std::numeric_limits<size_t>::max());
  ~GrowingTriangulation();
  GrowingTriangulation(const GrowingTriangulation&) = delete;
  GrowingTriangulation& operator=(const GrowingTriangulation&) = delete;

  /// Inserts the rows of V after those inserted so far (V holds those first, unchanged).
  void insert(const Points& V);
  /// The triangles inside the domain over the vertices inserted, counter-clockwise.
  Triangles triangles();

private:
  struct State;
  std::unique_ptr<State> state;
};

/// Triangulates the convex hull of V with the segments constraints kept as edges, where the
/// segments may cross each other: each crossing becomes a new vertex, appended to V (which grows
/// from #V to #V + #crossings rows). Every triangle returned then lies inside one triangle of any
/// triangulation of the hull whose edges are all among the segments (an overlay).
Triangles overlayTriangulation(Points& V, const std::vector<std::pair<int, int>>& constraints);
} // namespace strainmorph

#endif
