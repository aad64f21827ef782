#include "Slit.h"

#include "ConstrainedTriangulation.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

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
/// Points of the spine while it is smoothed, and smoothing passes.
constexpr int spinePoints = 64;
constexpr int spineSmoothing = 8;
/// A spine's ends are cut back to where the room is at least this fraction of its median room.
constexpr double spineEndRoom = 0.5;
/// The spine is kept as a polyline within this fraction of its median room of its smooth curve.
constexpr double spineDeviation = 0.05;
/// Cyclic shifts tried when pairing the hole's points with a spine slit's.
constexpr int spineShifts = 512;

using Room = std::function<double(const Eigen::Vector2d&)>;

/// Cumulative arc length along a polyline (first entry 0).
std::vector<double> arcLengths(const std::vector<Eigen::Vector2d>& path)
{
  std::vector<double> arc(path.size(), 0.0);
  for (size_t i = 1; i < path.size(); ++i)
  {
    arc[i] = arc[i - 1] + (path[i] - path[i - 1]).norm();
  }
  return arc;
}

/// The point at arc length s along path (arc its arcLengths), clamped to the ends.
Eigen::Vector2d pointAt(const std::vector<Eigen::Vector2d>& path, const std::vector<double>& arc, double s)
{
  const size_t i = static_cast<size_t>(
    std::clamp<std::ptrdiff_t>(std::upper_bound(arc.begin(), arc.end(), s) - arc.begin(), 1,
      static_cast<std::ptrdiff_t>(arc.size()) - 1));
  const double length = arc[i] - arc[i - 1];
  const double f = length > 0.0 ? std::clamp((s - arc[i - 1]) / length, 0.0, 1.0) : 0.0;
  return (1.0 - f) * path[i - 1] + f * path[i];
}

/// count points evenly spaced by arc length along path, from end to end.
std::vector<Eigen::Vector2d> resampled(const std::vector<Eigen::Vector2d>& path, int count)
{
  const std::vector<double> arc = arcLengths(path);
  std::vector<Eigen::Vector2d> points(static_cast<size_t>(count));
  for (int k = 0; k < count; ++k)
  {
    points[static_cast<size_t>(k)] = pointAt(path, arc, arc.back() * k / (count - 1));
  }
  return points;
}

/// The points of path that keep every other point within tolerance of the polyline through
/// them (Douglas-Peucker), ends kept.
std::vector<Eigen::Vector2d> simplified(const std::vector<Eigen::Vector2d>& path, double tolerance)
{
  std::vector<char> kept(path.size(), 0);
  kept.front() = kept.back() = 1;
  std::vector<std::pair<size_t, size_t>> spans{ { 0, path.size() - 1 } };
  while (!spans.empty())
  {
    const auto [first, last] = spans.back();
    spans.pop_back();
    size_t farthest = first;
    double distance = tolerance;
    for (size_t k = first + 1; k < last; ++k)
    {
      const double d = segmentDistance(path[k], path[first], path[last]);
      if (d > distance)
      {
        distance = d;
        farthest = k;
      }
    }
    if (farthest != first)
    {
      kept[farthest] = 1;
      spans.emplace_back(first, farthest);
      spans.emplace_back(farthest, last);
    }
  }
  std::vector<Eigen::Vector2d> points;
  for (size_t k = 0; k < path.size(); ++k)
  {
    if (kept[k])
    {
      points.push_back(path[k]);
    }
  }
  return points;
}

/// The spine of a shape without holes (see Slit.h): the longest path between triangles of its
/// outer loop's constrained Delaunay triangulation, each step from a triangle's centroid
/// through the midpoint of the edge it shares with the next (the chordal axis), smoothed, its
/// ends cut back to where room is at least spineEndRoom times its median along the spine.
/// Empty when what is left is no longer than twice the stroke's width (4 times the room).
std::vector<Eigen::Vector2d> shapeSpine(const Points& outer, const Room& room)
{
  const int n = static_cast<int>(outer.rows());
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < n; ++i)
  {
    edges.emplace_back(i, (i + 1) % n);
  }
  const Triangles triangles = constrainedDelaunay(outer, edges);
  const int count = static_cast<int>(triangles.rows());
  // The triangles' adjacency (a tree: the shape has no holes), through each shared edge.
  std::map<std::pair<int, int>, int> firstOfEdge;
  std::vector<std::vector<std::pair<int, Eigen::Vector2d>>> neighbours(static_cast<size_t>(count));
  std::vector<Eigen::Vector2d> centroid(static_cast<size_t>(count));
  for (int t = 0; t < count; ++t)
  {
    centroid[t] = (outer.row(triangles(t, 0)) + outer.row(triangles(t, 1)) + outer.row(triangles(t, 2)))
                    .transpose() / 3.0;
    for (int c = 0; c < 3; ++c)
    {
      const int a = triangles(t, c), b = triangles(t, (c + 1) % 3);
      const auto key = std::minmax(a, b);
      const auto [it, inserted] = firstOfEdge.emplace(key, t);
      if (!inserted)
      {
        const Eigen::Vector2d middle = 0.5 * (outer.row(a) + outer.row(b)).transpose();
        neighbours[t].emplace_back(it->second, middle);
        neighbours[it->second].emplace_back(t, middle);
      }
    }
  }
  if (count == 0)
  {
    return {};
  }
  // The tree's longest path: the farthest triangle from any, then the farthest from that.
  std::vector<int> parent(static_cast<size_t>(count));
  const auto farthestFrom = [&](int start) {
    std::vector<double> distance(static_cast<size_t>(count), -1.0);
    std::vector<int> stack{ start };
    distance[start] = 0.0;
    parent[start] = -1;
    int farthest = start;
    while (!stack.empty())
    {
      const int t = stack.back();
      stack.pop_back();
      farthest = distance[t] > distance[farthest] ? t : farthest;
      for (const auto& [u, middle] : neighbours[t])
      {
        if (distance[u] < 0.0)
        {
          distance[u] = distance[t] + (middle - centroid[t]).norm() + (centroid[u] - middle).norm();
          parent[u] = t;
          stack.push_back(u);
        }
      }
    }
    return farthest;
  };
  const int end = farthestFrom(farthestFrom(0));
  std::vector<Eigen::Vector2d> path{ centroid[end] };
  for (int t = end; parent[t] >= 0; t = parent[t])
  {
    for (const auto& [u, middle] : neighbours[t])
    {
      if (u == parent[t])
      {
        path.push_back(middle);
      }
    }
    path.push_back(centroid[parent[t]]);
  }
  if (path.size() < 2)
  {
    return {};
  }
  // The chordal axis zigzags between the edges' midpoints: smoothed with its ends held.
  path = resampled(path, spinePoints);
  for (int pass = 0; pass < spineSmoothing; ++pass)
  {
    std::vector<Eigen::Vector2d> smoothed = path;
    for (size_t i = 1; i + 1 < path.size(); ++i)
    {
      smoothed[i] = 0.25 * (path[i - 1] + path[i + 1]) + 0.5 * path[i];
    }
    path.swap(smoothed);
  }
  std::vector<double> rooms(path.size());
  std::transform(path.begin(), path.end(), rooms.begin(), room);
  std::vector<double> sorted = rooms;
  std::nth_element(sorted.begin(), sorted.begin() + static_cast<std::ptrdiff_t>(sorted.size() / 2), sorted.end());
  const double enough = spineEndRoom * sorted[sorted.size() / 2];
  size_t first = 0, last = path.size();
  while (first < last && !(rooms[first] >= enough))
  {
    ++first;
  }
  while (last > first && !(rooms[last - 1] >= enough))
  {
    --last;
  }
  // A spine shorter than the stroke is wide gains nothing over a straight slit.
  const std::vector<Eigen::Vector2d> kept(path.begin() + static_cast<std::ptrdiff_t>(first),
    path.begin() + static_cast<std::ptrdiff_t>(last));
  if (kept.size() < 2 || !(arcLengths(kept).back() > 4.0 * sorted[sorted.size() / 2]))
  {
    return {};
  }
  // Its bends only, within a small fraction of the room: each is a slit point on both sides.
  return simplified(resampled(kept, spinePoints), spineDeviation * sorted[sorted.size() / 2]);
}

/// A slit along path (tip to tip) for hole: the slit as a loop, along one side from the first
/// tip to the last and back along the other, its points the hole's at the same normalized arc
/// length from a shift, the one whose points are nearest the hole's (least squares). Each of
/// path's points is a slit point on each side (its tips once), so that both sides lie on the
/// path: a hole point near one (within a quarter of its edge) goes there, else a point is
/// added on the hole's edge.
SlitLoop slitAlong(std::vector<Eigen::Vector2d> path, const Points& hole)
{
  const std::vector<double> arc = arcLengths(path);
  const double length = arc.back();
  const Eigen::Index n = hole.rows();
  std::vector<double> holeArc = arcParameters(hole, 0); // and 1 for the way back to point 0
  holeArc.push_back(1.0);
  // Loop parameter u in [0, 2): the first side for u < 1, back along the other for u >= 1;
  // hole arc a goes to u = 2 (a + shift), modulo 2.
  const auto along = [&](double u) { return length * (u < 1.0 ? u : 2.0 - u); };
  const auto loopParameter = [](double a, double shift) {
    const double u = a + shift;
    return 2.0 * (u - std::floor(u));
  };
  double shift = 0.0, bestDistance = std::numeric_limits<double>::infinity();
  for (int k = 0; k < spineShifts; ++k)
  {
    const double tried = static_cast<double>(k) / spineShifts;
    double distance = 0.0;
    for (Eigen::Index i = 0; i < n; ++i)
    {
      distance += (pointAt(path, arc, along(loopParameter(holeArc[i], tried))) - hole.row(i).transpose())
                    .squaredNorm();
    }
    if (distance < bestDistance)
    {
      bestDistance = distance;
      shift = tried;
    }
  }
  // The slit's points by hole arc: the hole's own (u given by the shift, or a path point's),
  // then those added.
  struct Place
  {
    double a;
    Eigen::Index edge;
    double fraction;
    double u;
  };
  std::vector<Place> places;
  for (Eigen::Index i = 0; i < n; ++i)
  {
    places.push_back({ holeArc[i], i, 0.0, loopParameter(holeArc[i], shift) });
  }
  // The path's points, on each side (the tips once), by hole arc.
  std::vector<std::pair<double, double>> bends; // (a, u)
  for (size_t j = 0; j < path.size(); ++j)
  {
    for (const bool firstSide : { true, false })
    {
      if (!firstSide && (j == 0 || j + 1 == path.size()))
      {
        continue; // a tip is on both sides
      }
      const double u = firstSide ? arc[j] / length : 2.0 - arc[j] / length;
      const double a = 0.5 * u - shift;
      bends.emplace_back(a - std::floor(a), u);
    }
  }
  std::sort(bends.begin(), bends.end());
  // A hole point takes the bend nearest it when that is within a quarter of its shorter edge
  // (so that no other bend or hole point lies between them, and the order stays).
  std::vector<char> taken(bends.size(), 0);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const double reach = 0.25 * std::min(holeArc[i + 1] - holeArc[i], i > 0 ? holeArc[i] - holeArc[i - 1] : 1.0 - holeArc[n - 1]);
    size_t nearest = 0;
    double distance = std::numeric_limits<double>::infinity();
    for (size_t b = 0; b < bends.size(); ++b)
    {
      const double d = std::abs(bends[b].first - holeArc[i]);
      const double cyclic = std::min(d, 1.0 - d);
      if (cyclic < distance)
      {
        distance = cyclic;
        nearest = b;
      }
    }
    if (distance <= reach && !taken[nearest])
    {
      taken[nearest] = 1;
      places[i].u = bends[nearest].second;
    }
  }
  for (size_t b = 0; b < bends.size(); ++b)
  {
    if (!taken[b])
    {
      const double a = bends[b].first;
      const Eigen::Index edge = std::min<Eigen::Index>(
        n - 1, std::upper_bound(holeArc.begin(), holeArc.end(), a) - holeArc.begin() - 1);
      const double edgeArc = holeArc[edge + 1] - holeArc[edge];
      places.push_back({ a, edge, edgeArc > 0.0 ? (a - holeArc[edge]) / edgeArc : 0.0, bends[b].second });
    }
  }
  std::sort(places.begin(), places.end(), [](const Place& p, const Place& q) { return p.a < q.a; });
  const Eigen::Index count = static_cast<Eigen::Index>(places.size());
  SlitLoop slit;
  slit.closed.resize(count, 2);
  for (Eigen::Index i = 0; i < count; ++i)
  {
    slit.holePoints.emplace_back(places[i].edge, places[i].fraction);
    slit.closed.row(i) = pointAt(path, arc, along(places[i].u)).transpose();
  }
  double spacing = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < count; ++i)
  {
    spacing = std::min(spacing, (slit.closed.row((i + 1) % count) - slit.closed.row(i)).norm());
  }
  // Pushed apart along the path's normal (its points' bisectors, interpolated), by a width that
  // falls to zero at the tips as across an ellipse; the sides swapped if that is not clockwise.
  std::vector<Eigen::Vector2d> normals(path.size());
  for (size_t i = 0; i < path.size(); ++i)
  {
    const Eigen::Vector2d before = (path[i] - path[i > 0 ? i - 1 : i]).normalized();
    const Eigen::Vector2d after = (path[std::min(i + 1, path.size() - 1)] - path[i]).normalized();
    const Eigen::Vector2d d = (i == 0 ? after : i + 1 == path.size() ? before : before + after);
    normals[i] = Eigen::Vector2d(-d(1), d(0)).normalized();
  }
  for (const double sign : { 1.0, -1.0 })
  {
    slit.open = slit.closed;
    for (Eigen::Index i = 0; i < count; ++i)
    {
      const double s = along(places[i].u);
      const double x = 2.0 * s / length - 1.0;
      const double side = places[i].u < 1.0 ? sign : -sign;
      slit.open.row(i) += (side * openWidth * spacing * std::sqrt(std::max(0.0, 1.0 - x * x)) *
        pointAt(normals, arc, s).normalized()).transpose();
    }
    if (polygonArea(slit.open) < 0.0)
    {
      break; // clockwise, as holes are
    }
  }
  slit.path = std::move(path);
  return slit;
}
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
    for (size_t i = 1; i < slit.path.size(); ++i)
    {
      obstacles.emplace_back(slit.path[i - 1], slit.path[i]);
    }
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
  if (placement == SlitPlacement::Spine && shape.loops.size() == 1 && placed.empty())
  {
    std::vector<Eigen::Vector2d> spine = shapeSpine(shape.loops[0], room);
    if (!spine.empty())
    {
      SlitLoop slit = slitAlong(std::move(spine), hole);
      // Its open loop must be a hole of the shape, clear of its boundary (else straight).
      Shape opened = shape;
      opened.loops.push_back(slit.open);
      if (!loopsIntersect(opened) && insideShape(shape, slit.open.row(0).transpose()))
      {
        return slit;
      }
    }
  }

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
  slit.path = { centre + reachForward * direction, centre - reachBackward * direction };
  for (Eigen::Index i = 0; i < n; ++i)
  {
    slit.holePoints.emplace_back(i, 0.0);
  }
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
