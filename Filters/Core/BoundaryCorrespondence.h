/**
 * @file BoundaryCorrespondence.h
 * @brief Consistent boundaries: corresponding loops of two shapes with equally many,
 * corresponding points.
 *
 * Anchors (equal ids on both shapes) pin corresponding points; between two anchors, the points
 * of both loops are merged by normalized arc length, each shape keeping its own input points
 * exactly. Without anchors, the correspondence is found automatically: the target is aligned to
 * the source by a similarity (centroid, scale, rotation) and the cyclic shift that best matches
 * the loops by arc length is taken (inner anchor pairs weigh in the rotation and shift, a quarter
 * as much as the outline), or the shift that least distorts the map between the interiors,
 * optionally with the loops' corners matched as anchors; holes are paired by position after that
 * alignment. With anchors on the outer loops, the alignment's turn is the one that best fits the
 * outer loops as the anchors pair them.
 * A hole left without a partner (the shapes have different numbers of holes) is paired with a
 * slit placed in the other shape (Slit.h), from which it opens during the morph.
 */
#ifndef strainmorph_BoundaryCorrespondence_h
#define strainmorph_BoundaryCorrespondence_h

#include "Shape.h"
#include "Slit.h"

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

/// A loop pair whose hole is in one shape only: the other shape has a slit there.
struct SlitPairing
{
  /// Index of the pair in BoundaryCorrespondence::loops.
  size_t loop = 0;
  /// 0 when the slit is in the source (the hole in the target), 1 the other way round.
  int shape = 0;
  /// The slit; the pair holds its open loop, meshed first and closed after.
  SlitLoop slit;
};

/// The loops of two shapes, paired: loop 0 the outer boundaries, then the holes (those of both
/// shapes first, then those of one shape with a slit in the other), then each pair of inner
/// anchors as a loop of one point.
struct BoundaryCorrespondence
{
  std::vector<LoopPair> loops;
  std::vector<SlitPairing> slits;
  /// Corners matched as anchors (see correspondBoundaries' withCorners).
  int cornerAnchors = 0;
  /// With ShiftChoice::LeastDistorted, how much less distorted the outer loops' boundary map is
  /// at the shift taken than at the aligned one (in mean log energy density; 0 otherwise).
  double shiftGain = 0.0;
  /// The turn of the similarity that aligns the target's outer loop to the source's at the
  /// shift taken (radians, in [-pi, pi]): about the turn the morph makes.
  double turn = 0.0;
};

/// How the cyclic shift of two outer loops without anchors is chosen.
enum class ShiftChoice
{
  /// Best matches the loops' positions after the similarity alignment.
  Aligned,
  /// Least distorts the boundary map over the interiors: each loop's constrained Delaunay
  /// triangulation (boundary points only, at most 1/128 of the perimeter apart, and the inner
  /// anchors) mapped onto the other shape by the correspondence, scored by the area-weighted mean
  /// log of the symmetric Dirichlet energy density of its triangles (inverted ones counting as a
  /// density of 10^4), both ways, over 256 shifts. This follows strokes rather than positions:
  /// an S and a Z, bending the other way, get their stroke ends matched.
  LeastDistorted,
  /// As Aligned, with a turn of the fit costing a little over the shifts, so that shapes given
  /// in the same orientation whose outlines fit about as well turned (an O against a D, nearly
  /// symmetric under half a turn) are matched unturned rather than spun by the morph.
  Unturned
};

/// Appends to pair the points strictly between the ends of two corresponding open polylines
/// (#P by 2 each, at least 2 points), merged by normalized arc length: each polyline keeps its
/// own points exactly and gets the other's as points interpolated at the same arc length.
void appendMergedPolyline(const Points& source, const Points& target, LoopPair& pair);

/// Pairs the loops of normalized shapes (see normalizeShape) and makes their points correspond.
/// Fails, naming the problem, when an anchor id is on one shape only or twice on one, inside one
/// shape but on the boundary of the other, anchors of one loop are on different loops of the
/// other, or anchors follow each other in a different order along the two boundaries. Holes of
/// one shape only get slits placed as placement says. With withCorners, a loop pair without
/// anchors also gets its corners matched as anchors: points where the loops turn by more than
/// 50 degrees, paired (in order, each at most once) when they lie within 8 % of the perimeter of
/// each other along the aligned loops and turn alike, so that a stroke end meets a stroke end
/// where plain arc length would slide it along the outline. shiftChoice says how the outer
/// loops' cyclic shift is chosen (the rotation is the best one at that shift).
Status correspondBoundaries(const Shape& source, const Shape& target,
  BoundaryCorrespondence& correspondence, SlitPlacement placement = SlitPlacement::NearestRoomy,
  bool withCorners = false, ShiftChoice shiftChoice = ShiftChoice::Aligned);
} // namespace strainmorph

#endif
