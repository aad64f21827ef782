/**
 * @file Slit.h
 * @brief A zero-width slit in a shape, from which a hole of the other shape opens
 * (the paper's letters A and B, its Figure 6).
 *
 * The slit is a straight segment inside the shape, placed where the hole lands after aligning
 * the two shapes (or, when that is outside or too near the boundary, at the nearest roomy
 * point, or on request the roomiest one), along the hole's longest extent and no longer than it, kept clear of the boundary and
 * of earlier slits. The hole's points go, in order and by arc length, to one side of the segment
 * from tip to tip and back along the other side: one slit point per hole point.
 *
 * Or, for a shape without holes that needs one slit, the slit follows the shape's spine from
 * end to end (the longest path of its chordal axis). A short straight slit in a stroke (an S against an O)
 * makes the hole's ring grow out of a small part of the stroke, and the map between the
 * shapes stretches most of them tens of times one way against the other (S -> O: median
 * anisotropy 31, the 39 % of the area where it exceeds 42 cannot hold a triangle of 15 degrees
 * in both meshes). Along the spine each side of the stroke becomes one side of the ring.
 */
#ifndef strainmorph_Slit_h
#define strainmorph_Slit_h

#include "Shape.h"

#include <utility>
#include <vector>

namespace strainmorph
{
/// A slit and the thin loop it is meshed as.
struct SlitLoop
{
  /// The hole's points the slit's correspond to: for slit point i, on the hole's edge from its
  /// point holePoints[i].first to the next, at the fraction holePoints[i].second of that edge
  /// (0 for the hole's own point). A straight slit takes the hole's points as they are; a
  /// curved one adds points at its bends, so that both its sides lie on its centre line.
  std::vector<std::pair<Eigen::Index, double>> holePoints;
  /// #P by 2: the slit's points at zero width, point i corresponding to hole point i (of
  /// holePoints).
  Points closed;
  /// #P by 2: the same points pushed apart across the segment by a small fraction of their
  /// spacing, a clockwise simple loop (a hole) to mesh around before the slit is closed.
  Points open;
  /// The slit's centre line from tip to tip (the two tips for a straight slit).
  std::vector<Eigen::Vector2d> path;
};

/// Where a slit goes when the aligned hole centre has too little room.
enum class SlitPlacement
{
  /// The roomy point nearest the aligned hole centre (the default).
  NearestRoomy,
  /// The roomiest point of the shape (the meshing tries each placement and keeps the best meshes).
  Roomiest,
  /// Along the shape's spine, for a shape with no holes and no slit yet (else as
  /// NearestRoomy), the hole's points going to the slit at the cyclic arc-length shift nearest
  /// to them (least squares).
  Spine
};

/// Places a slit in shape for hole (#P by 2, at least 3 points, clockwise, already mapped into
/// the shape's frame), clear of the shape's loops and of the slits already placed.
SlitLoop placeSlit(const Shape& shape, const Points& hole, const std::vector<SlitLoop>& placed,
  SlitPlacement placement = SlitPlacement::NearestRoomy);
} // namespace strainmorph

#endif
