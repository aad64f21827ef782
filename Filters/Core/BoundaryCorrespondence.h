/**
 * @file BoundaryCorrespondence.h
 * @brief Consistent boundaries: corresponding loops of two shapes with equally many,
 * corresponding points.
 *
 * Anchors (equal ids on both shapes) pin corresponding points; between two anchors, the points
 * of both loops are merged by normalized arc length, each shape keeping its own input points
 * exactly. Without anchors, the correspondence is found automatically: the target is aligned to
 * the source by a similarity (centroid, scale, rotation) and the cyclic shift that best matches
 * the loops by arc length is taken; holes are paired by position after that alignment.
 */
#ifndef strainmorph_BoundaryCorrespondence_h
#define strainmorph_BoundaryCorrespondence_h

#include "Shape.h"

namespace strainmorph
{
/// One pair of corresponding loops.
struct LoopPair
{
  /// #P by 2 each, point i of one corresponding to point i of the other.
  Points source;
  Points target;
  /// Anchor id of each point, or -1.
  std::vector<int> anchors;
  /// Whether each point is an input point of the source / of the target (else it was added).
  std::vector<bool> sourceInput;
  std::vector<bool> targetInput;
};

/// The loops of two shapes, paired: loop 0 the outer boundaries, then the holes.
struct BoundaryCorrespondence
{
  std::vector<LoopPair> loops;
};

/// Appends to pair the points strictly between the ends of two corresponding open polylines
/// (#P by 2 each, at least 2 points), merged by normalized arc length: each polyline keeps its
/// own points exactly and gets the other's as points interpolated at the same arc length.
void appendMergedPolyline(const Points& source, const Points& target, LoopPair& pair);

/// Pairs the loops of normalized shapes (see normalizeShape) and makes their points correspond.
/// Fails, naming the problem, when the shapes have different numbers of holes, an anchor id is
/// on one shape only or twice on one, anchors of one loop are on different loops of the other,
/// or anchors follow each other in a different order along the two boundaries.
Status correspondBoundaries(
  const Shape& source, const Shape& target, BoundaryCorrespondence& correspondence);
} // namespace strainmorph

#endif
