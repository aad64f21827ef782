/**
 * @file OutlineLoops.h
 * @brief The closed boundary loops of a shape from the cells it comes in: polygons that are
 * its loops or a mesh of it, and polylines in any pieces.
 *
 * Shapes reach the filter as other tools make them: ParaView's Regular Polygon source gives
 * the same loop as a polygon and as a polyline, a contour of an image gives thousands of
 * two-point lines in no order (with zero-length ones where the contour passes through a grid
 * point), a triangulated or meshed shape gives its cells. Points at the same position are
 * one point; the loops are what those cells bound.
 */
#ifndef strainmorph_OutlineLoops_h
#define strainmorph_OutlineLoops_h

#include "Mesh.h"
#include "Status.h"

#include <vector>

namespace strainmorph
{
/// Cells as lists of point ids: polygons (cyclic) or polylines (open, or closing on their
/// first point's position).
using PointIdLists = std::vector<std::vector<long long>>;

/// The loops found, as point ids.
struct OutlineLoops
{
  /// For each input point, the point that stands for its position: the first id there.
  std::vector<long long> representative;
  /// Each loop's points in order (representatives), its first point not repeated.
  std::vector<std::vector<long long>> loops;
  /// Representatives of the points of a mesh's cells that lie on none of its loops (empty
  /// when the polygons are loops).
  std::vector<long long> interiorPoints;
};

/// The loops of the cells on positions (#P by 2, ids 0 .. #P - 1). Polygons that share an edge
/// (with three distinct points or more) are a mesh of the shape: its loops are the edges of one
/// polygon only, chained. Otherwise each polygon is a loop as given (its repeated consecutive
/// points and a last point repeating the first dropped). Polyline edges (of nonzero length,
/// each counted once) chain into loops, each starting at the first point of its first
/// polyline. A loop that repeats an earlier one, either way round, is dropped.
/// Fails, with a message that completes "the shape ...", on an edge of more than two polygons
/// of a mesh, on polylines that end (an open loop), and on boundaries or polylines that pass
/// through a point more than once (loops that touch or branch there).
Status findOutlineLoops(const Points& positions, const PointIdLists& polygons,
  const PointIdLists& polylines, OutlineLoops& result);
} // namespace strainmorph

#endif
