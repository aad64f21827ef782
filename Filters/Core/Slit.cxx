#include "Slit.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <limits>

namespace strainmorph
{
namespace
{
/// Grid of candidate centres per side when the aligned hole centre has too little room.
constexpr int candidateGrid = 48;
/// Most steps taken along a direction when finding how far a slit can reach.
constexpr int maximumReachSteps = 4096;
/// Half-width of the open slit loop, as a fraction of its closest point spacing.
constexpr double openWidth = 0.02;
} // namespace

SlitLoop placeSlit(const Shape& shape, const Points& hole, const std::vector<SlitLoop>& placed,
  SlitPlacement placement)
{
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> obstacles;
  for (const Points& loop : shape.loops)
  {
    for (Eigen::Index i = 0; i < loop.rows(); ++i)
    {
      obstacles.emplace_back(loop.row(i), loop.row((i + 1) % loop.rows()));
    }
  }
  for (const SlitLoop& slit : placed)
  {
    obstacles.emplace_back(slit.tips[0], slit.tips[1]);
  }
  // Room at p: its distance to the boundary and earlier slits, 0 outside the shape.
  auto room = [&](const Eigen::Vector2d& p) {
    if (!insideShape(shape, p))
    {
      return 0.0;
    }
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& [a, b] : obstacles)
    {
      nearest = std::min(nearest, segmentDistance(p, a, b));
    }
    return nearest;
  };

  // The hole's longest extent: its principal axis, and the middle of its span along it.
  const Eigen::RowVector2d mean = hole.colwise().mean();
  const Points centred = hole.rowwise() - mean;
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> principal(centred.transpose() * centred);
  const Eigen::Vector2d axis = principal.eigenvectors().col(1);
  const Eigen::VectorXd along = centred * axis;
  const double halfLength = 0.5 * (along.maxCoeff() - along.minCoeff());
  Eigen::Vector2d centre = mean.transpose() + 0.5 * (along.maxCoeff() + along.minCoeff()) * axis;

  // Keep the centre if it has a fair share of the shape's room, else take the nearest point
  // that has.
  const Eigen::Vector2d lo = shape.loops[0].colwise().minCoeff(), hi = shape.loops[0].colwise().maxCoeff();
  std::vector<std::pair<Eigen::Vector2d, double>> candidates;
  double roomiest = 0.0;
  for (int i = 0; i < candidateGrid; ++i)
  {
    for (int j = 0; j < candidateGrid; ++j)
    {
      const Eigen::Vector2d p = lo +
        Eigen::Vector2d((i + 0.5) / candidateGrid, (j + 0.5) / candidateGrid).cwiseProduct(hi - lo);
      candidates.emplace_back(p, room(p));
      roomiest = std::max(roomiest, candidates.back().second);
    }
  }
  if (room(centre) < 0.25 * roomiest)
  {
    const Eigen::Vector2d aligned = centre;
    double nearest = std::numeric_limits<double>::infinity();
    for (const auto& [p, r] : candidates)
    {
      const bool eligible = placement == SlitPlacement::Roomiest ? r == roomiest : r >= 0.5 * roomiest;
      if (eligible && (p - aligned).norm() < nearest)
      {
        nearest = (p - aligned).norm();
        centre = p;
      }
    }
  }

  // The direction, among eight, along which the slit reaches farthest (up to the hole's half
  // length each way) staying at least half the centre's room away from everything.
  const double centreRoom = room(centre);
  const double step =
    std::max(std::min(halfLength / 64.0, 0.25 * centreRoom), halfLength / maximumReachSteps);
  auto reach = [&](const Eigen::Vector2d& direction) {
    double t = 0.0;
    while (t + step <= halfLength && room(centre + (t + step) * direction) >= 0.5 * centreRoom)
    {
      t += step;
    }
    return t;
  };
  Eigen::Vector2d direction = axis;
  double reachForward = 0.0, reachBackward = 0.0;
  for (int k = 0; k < 8; ++k)
  {
    const double angle = k * std::acos(-1.0) / 8.0;
    const Eigen::Vector2d d = Eigen::Rotation2Dd(angle) * axis;
    const double forward = reach(d), backward = reach(-d);
    if (forward + backward > reachForward + reachBackward)
    {
      direction = d;
      reachForward = forward;
      reachBackward = backward;
    }
  }

  // Hole points to the slit: the hole's extreme points along the direction become the tips,
  // each arc between them one side, by normalized arc length.
  const Eigen::Index n = hole.rows();
  const Eigen::VectorXd projection = (hole.rowwise() - centre.transpose()) * direction;
  Eigen::Index first = 0, last = 0;
  projection.maxCoeff(&first);
  projection.minCoeff(&last);
  const Eigen::Index sideCount = (last - first + n) % n;
  std::vector<double> arc(static_cast<size_t>(n + 1), 0.0); // from the first tip
  for (Eigen::Index k = 0; k < n; ++k)
  {
    arc[k + 1] = arc[k] + (hole.row((first + k + 1) % n) - hole.row((first + k) % n)).norm();
  }
  SlitLoop slit;
  slit.tips[0] = centre + reachForward * direction;
  slit.tips[1] = centre - reachBackward * direction;
  slit.closed.resize(n, 2);
  std::vector<double> across(static_cast<size_t>(n)); // +-sqrt(1 - x^2), by side
  for (Eigen::Index k = 0; k < n; ++k)
  {
    const bool firstSide = k <= sideCount;
    const double fraction = firstSide ? arc[k] / arc[sideCount]
                                      : (arc[k] - arc[sideCount]) / (arc[n] - arc[sideCount]);
    const double x = firstSide ? 1.0 - 2.0 * fraction : 2.0 * fraction - 1.0;
    const Eigen::Index i = (first + k) % n;
    slit.closed.row(i) =
      (centre + x * (x >= 0.0 ? reachForward : reachBackward) * direction).transpose();
    across[i] = (firstSide ? 1.0 : -1.0) * std::sqrt(std::max(0.0, 1.0 - x * x));
  }
  double spacing = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < n; ++i)
  {
    spacing = std::min(spacing, (slit.closed.row((i + 1) % n) - slit.closed.row(i)).norm());
  }
  const Eigen::Vector2d normal(-direction(1), direction(0));
  for (const double sign : { 1.0, -1.0 })
  {
    slit.open = slit.closed;
    for (Eigen::Index i = 0; i < n; ++i)
    {
      slit.open.row(i) += (sign * openWidth * spacing * across[i] * normal).transpose();
    }
    if (polygonArea(slit.open) < 0.0)
    {
      break; // clockwise, as holes are
    }
  }
  return slit;
}
} // namespace strainmorph
