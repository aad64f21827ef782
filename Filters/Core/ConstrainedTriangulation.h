/**
 * @file ConstrainedTriangulation.h
 * @brief Constrained Delaunay triangulation (CGAL) of a polygonal domain with given vertices.
 */
#ifndef strainmorph_ConstrainedTriangulation_h
#define strainmorph_ConstrainedTriangulation_h

#include "Mesh.h"

#include <utility>
#include <vector>

namespace strainmorph
{
/// Triangles, #T by 3 vertex ids, counter-clockwise.
using Triangles = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// Triangulates the vertices V (#V by 2, distinct) with the segments constraints (pairs of
/// vertex ids) kept as edges, and returns the triangles inside the domain the constraints bound:
/// a triangle is kept when reaching it from outside crosses an odd number of constraints.
Triangles constrainedDelaunay(const Points& V, const std::vector<std::pair<int, int>>& constraints);
} // namespace strainmorph

#endif
