#include "RigidMotion.h"

#include <Eigen/Geometry>

#include <cmath>
#include <limits>

namespace strainmorph
{
namespace
{
Eigen::Vector2d areaCentroid(const Points& V, const Cells& cells)
{
  Eigen::Vector2d weighted = Eigen::Vector2d::Zero();
  double area = 0.0;
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    const int n = cellSize(cells, c);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (int k = 0; k < n; ++k)
    {
      mean += V.row(cells(c, k)).transpose();
    }
    // A vertex mean is the exact centroid of a triangle and close for a convex quad.
    const double a = std::abs(signedCellArea(V, cells, c));
    weighted += a * mean / n;
    area += a;
  }
  return area > 0.0 ? Eigen::Vector2d(weighted / area) : Eigen::Vector2d(V.colwise().mean());
}

Eigen::Matrix2d rotation(double angle)
{
  return Eigen::Rotation2Dd(angle).toRotationMatrix();
}
} // namespace

ReferencePoints chooseReferencePoints(
  const Points& source, const Points& target, const Cells& cells, const ReferencePoints& requested)
{
  constexpr double pi = 3.14159265358979323846;
  ReferencePoints chosen = requested;
  if (chosen.a < 0)
  {
    const Eigen::Vector2d centroid = areaCentroid(source, cells);
    (source.rowwise() - centroid.transpose()).rowwise().squaredNorm().minCoeff(&chosen.a);
  }
  if (chosen.b >= 0)
  {
    return chosen;
  }
  // Best-fit rotation of target onto source about their centroids (2D Kabsch).
  const Eigen::RowVector2d sourceCentre = source.colwise().mean();
  const Eigen::RowVector2d targetCentre = target.colwise().mean();
  double dot = 0.0, cross = 0.0;
  for (Eigen::Index v = 0; v < source.rows(); ++v)
  {
    const Eigen::RowVector2d p = source.row(v) - sourceCentre;
    const Eigen::RowVector2d q = target.row(v) - targetCentre;
    dot += p.dot(q);
    cross += p(0) * q(1) - p(1) * q(0);
  }
  const double bestTurn = std::atan2(cross, dot);
  const Eigen::VectorXd distance = (source.rowwise() - source.row(chosen.a)).rowwise().norm();
  const double farthest = distance.maxCoeff();
  double bestMismatch = std::numeric_limits<double>::infinity();
  for (Eigen::Index v = 0; v < source.rows(); ++v)
  {
    const Eigen::Vector2d from = source.row(v) - source.row(chosen.a);
    const Eigen::Vector2d to = target.row(v) - target.row(chosen.a);
    if (distance(v) < 0.5 * farthest || to.norm() == 0.0)
    {
      continue;
    }
    const double turn = std::atan2(from(0) * to(1) - from(1) * to(0), from.dot(to));
    const double mismatch = std::abs(std::remainder(turn - bestTurn, 2.0 * pi));
    if (mismatch < bestMismatch - 1e-12)
    {
      bestMismatch = mismatch;
      chosen.b = static_cast<int>(v);
    }
  }
  return chosen;
}

RigidFrame rigidFrame(const Points& V, const ReferencePoints& reference)
{
  RigidFrame frame;
  frame.origin = V.row(reference.a).transpose();
  const Eigen::Vector2d axis = V.row(reference.b).transpose() - frame.origin;
  frame.angle = std::atan2(axis(1), axis(0));
  return frame;
}

Points toFrame(const Points& V, const RigidFrame& frame)
{
  // Row vectors: local = (x - origin) R, i.e. R^T (x - origin) per point.
  return (V.rowwise() - frame.origin.transpose()) * rotation(frame.angle);
}

Points fromFrame(const Points& local, const RigidFrame& frame)
{
  return (local * rotation(frame.angle).transpose()).rowwise() + frame.origin.transpose();
}

RigidFrame interpolateFrame(const RigidFrame& from, const RigidFrame& to, double t)
{
  constexpr double pi = 3.14159265358979323846;
  double turn = std::remainder(to.angle - from.angle, 2.0 * pi);
  if (turn <= -pi)
  {
    turn += 2.0 * pi;
  }
  RigidFrame frame;
  frame.origin = (1.0 - t) * from.origin + t * to.origin;
  frame.angle = from.angle + t * turn;
  return frame;
}
} // namespace strainmorph
