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
 */
#ifndef strainmorph_Slit_h
#define strainmorph_Slit_h

#include "Shape.h"

#include <vector>

namespace strainmorph
{
/// A slit and the thin loop it is meshed as.
struct SlitLoop
{
  /// #P by 2: the slit's points at zero width, point i corresponding to hole point i.
  Points closed;
  /// #P by 2: the same points pushed apart across the segment by a small fraction of their
  /// spacing, a clockwise simple loop (a hole) to mesh around before the slit is closed.
  Points open;
  /// The slit's two tips.
  Eigen::Vector2d tips[2];
};

/// Where a slit goes when the aligned hole centre has too little room.
enum class SlitPlacement
{
  /// The roomy point nearest the aligned hole centre (the default).
  NearestRoomy,
  /// The roomiest point of the shape (the meshing tries both and keeps the better meshes).
  Roomiest
};

/// Places a slit in shape for hole (#P by 2, at least 3 points, already mapped into the
/// shape's frame), clear of the shape's loops and of the segments between the tips of the
/// slits already placed.
SlitLoop placeSlit(const Shape& shape, const Points& hole, const std::vector<SlitLoop>& placed,
  SlitPlacement placement = SlitPlacement::NearestRoomy);
} // namespace strainmorph

#endif
