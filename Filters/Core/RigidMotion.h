/**
 * @file RigidMotion.h
 * @brief Removing and restoring rigid motion with reference points A and B (paper, Fig. 1).
 *
 * A frame has its origin at A and its x axis along A -> B. Positions in a frame are rigid-motion
 * free; a morph frame at time t is rotated by angle_0 + t R and translated by A_0 + t T, with R
 * the rotation of A->B from source to target in (-pi, pi] and T the motion of A.
 */
#ifndef strainmorph_RigidMotion_h
#define strainmorph_RigidMotion_h

#include "Mesh.h"

namespace strainmorph
{
/// Vertex ids of the translation reference A and the rotation reference B.
struct ReferencePoints
{
  int a = -1;
  int b = -1;
};

/// Completes requested (-1 = automatic). A is the vertex nearest the area centroid of the
/// source. B is, among the vertices at least half as far from A as the farthest one (in the
/// source), the one whose direction from A turns from source to target by the angle closest to
/// the best-fit rotation of the whole mesh (area-weighted least squares), so that the
/// interpolated rigid motion follows the shape as a whole (ties: lowest id).
ReferencePoints chooseReferencePoints(
  const Points& source, const Points& target, const Cells& cells, const ReferencePoints& requested);

/// A frame with origin at A and x axis along A -> B, in world coordinates.
struct RigidFrame
{
  Eigen::Vector2d origin = Eigen::Vector2d::Zero();
  double angle = 0.0;
};

/// The frame of positions V for reference points.
RigidFrame rigidFrame(const Points& V, const ReferencePoints& reference);

/// World positions V expressed in frame.
Points toFrame(const Points& V, const RigidFrame& frame);

/// Positions local (in frame) expressed in world coordinates.
Points fromFrame(const Points& local, const RigidFrame& frame);

/// The frame at time t between from (t = 0) and to (t = 1): origin moves linearly, angle turns
/// by the rotation from -> to taken in (-pi, pi].
RigidFrame interpolateFrame(const RigidFrame& from, const RigidFrame& to, double t);
} // namespace strainmorph

#endif
