#include "BoundaryCorrespondence.h"

#include "ConstrainedTriangulation.h"
#include "MapRelaxation.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <sstream>
#include <tuple>

namespace strainmorph
{
namespace
{
constexpr int alignmentSamples = 128;
/// The weight of inner anchor pairs in the alignment, as a fraction of the outline's.
constexpr double pointWeight = 0.25;
/// With ShiftChoice::Unturned, a turn theta of the fit costs this times its points' squared norms
/// times (1 - cos theta) on top of its residual, among the shifts: shapes given in the same
/// orientation whose outlines fit about as well turned (an O against a D, nearly symmetric under
/// half a turn) are matched unturned, while a shape given turned (its fit there close to exact)
/// keeps its turn.
constexpr double turnCost = 0.05;
/// A loop turning by more than this at a point (radians, 50 degrees) has a corner there.
constexpr double cornerTurn = 0.8726646259971648;
/// Corners farther apart than this fraction of the perimeter, or differing in turn by more than
/// cornerTurnReach radians, are not matched.
constexpr double cornerReach = 0.08;
constexpr double cornerTurnReach = 1.0;
/// The shifts of the outer loops tried for the least distorted boundary map.
constexpr int distortionShifts = 2 * alignmentSamples;
/// They are tried every this many first, then one by one around the best of those.
constexpr int coarseShiftStep = 4;
/// A loop of more points is resampled to this many (when that keeps it simple) for the
/// distortion measure, which then costs a few milliseconds.
constexpr int distortionPoints = 2 * alignmentSamples;
/// The distortion (symmetric Dirichlet energy density) an inverted triangle counts as.
constexpr double invertedDistortion = 1e4;

/// The point at normalized arc length u along loop, starting at point start.
Eigen::Vector2d pointAtParameter(
  const Points& loop, Eigen::Index start, const std::vector<double>& s, double u)
{
  const Eigen::Index n = loop.rows();
  const auto next = std::upper_bound(s.begin(), s.end(), u);
  const Eigen::Index k = std::max<Eigen::Index>(0, (next - s.begin()) - 1);
  const double end = k + 1 < n ? s[k + 1] : 1.0;
  const double w = end > s[k] ? (u - s[k]) / (end - s[k]) : 0.0;
  return (1.0 - w) * loop.row((start + k) % n).transpose() +
    w * loop.row((start + k + 1) % n).transpose();
}

/// count points at equal arc length along loop from point 0.
Points resample(const Points& loop, int count = alignmentSamples)
{
  const std::vector<double> s = arcParameters(loop, 0);
  Points samples(count, 2);
  for (int i = 0; i < count; ++i)
  {
    samples.row(i) = pointAtParameter(loop, 0, s, static_cast<double>(i) / count);
  }
  return samples;
}

/// A similarity placing a loop's area centroid at the origin with unit RMS radius.
struct Normalization
{
  Eigen::Vector2d centroid;
  double scale;
};

Normalization normalization(const Points& loop)
{
  Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
  double area = 0.0;
  for (Eigen::Index i = 0; i < loop.rows(); ++i)
  {
    const Eigen::Vector2d p = loop.row(i);
    const Eigen::Vector2d q = loop.row((i + 1) % loop.rows());
    const double a = p(0) * q(1) - q(0) * p(1);
    centroid += a * (p + q);
    area += a;
  }
  centroid /= 3.0 * area;
  const Points samples = resample(loop);
  const double rms = std::sqrt((samples.rowwise() - centroid.transpose()).rowwise().squaredNorm().mean());
  return { centroid, rms };
}

Points normalized(const Points& loop, const Normalization& n)
{
  return (loop.rowwise() - n.centroid.transpose()) / n.scale;
}

/// The normalized arc length on target that best matches point 0 of source, over cyclic shifts
/// (all of them, or only the one nearest onlyShift when that is not negative), with the best
/// rotation (or the given one when rotation is fixed); with unturned, a turn costs turnCost.
/// Both loops are normalized.
/// Corresponding points sourcePoints and targetPoints (#A by 2 each, normalized alike) weigh in
/// the fit together a quarter as much as the loop: enough for inner anchors to fix the turn of a
/// nearly round outline, too little to override an outline that has a clear best turn (with
/// them weighing as much as the loop, S -> Z with inner anchors where its own mesh put them took
/// 5.8 times the point budget, with a quarter 1.2 times).
double bestShift(const Points& source, const Points& target, bool rotate, double& angle,
  const Points& sourcePoints = Points(0, 2), const Points& targetPoints = Points(0, 2),
  double onlyShift = -1.0, bool unturned = false)
{
  const Points p = resample(source);
  const Points q = resample(target);
  double pointDot = 0.0, pointCross = 0.0, pointSquares = 0.0;
  const double weight = sourcePoints.rows() > 0
    ? pointWeight * alignmentSamples / static_cast<double>(sourcePoints.rows())
    : 0.0;
  for (Eigen::Index i = 0; i < sourcePoints.rows(); ++i)
  {
    const Eigen::Vector2d a = sourcePoints.row(i), b = targetPoints.row(i);
    pointDot += weight * a.dot(b);
    pointCross += weight * (b(0) * a(1) - b(1) * a(0));
    pointSquares += weight * (a.squaredNorm() + b.squaredNorm());
  }
  const int first = onlyShift < 0.0
    ? 0
    : static_cast<int>(std::lround(onlyShift * alignmentSamples)) % alignmentSamples;
  const int last = onlyShift < 0.0 ? alignmentSamples : first + 1;
  double best = std::numeric_limits<double>::infinity();
  int bestShift = first;
  double bestAngle = angle;
  for (int shift = first; shift < last; ++shift)
  {
    double dot = pointDot, crossSum = pointCross, squares = pointSquares;
    for (int i = 0; i < alignmentSamples; ++i)
    {
      const Eigen::Vector2d a = p.row(i);
      const Eigen::Vector2d b = q.row((i + shift) % alignmentSamples);
      dot += a.dot(b);
      crossSum += b(0) * a(1) - b(1) * a(0);
      squares += a.squaredNorm() + b.squaredNorm();
    }
    const double theta = rotate ? std::atan2(crossSum, dot) : angle;
    const double residual = squares - 2.0 * (std::cos(theta) * dot + std::sin(theta) * crossSum);
    const double score = residual + (unturned ? turnCost * squares * (1.0 - std::cos(theta)) : 0.0);
    if (score < best)
    {
      best = score;
      bestShift = shift;
      bestAngle = theta;
    }
  }
  angle = bestAngle;
  return static_cast<double>(bestShift) / alignmentSamples;
}

/// A loop's interior as the boundary map sees it: the loop's points (or distortionPoints at equal
/// arc length when it has more and they make a simple loop), with points added so that no edge
/// is longer than 1 / alignmentSamples of the perimeter, then the inner points; the normalized arc
/// length of each loop point; the constrained Delaunay triangles inside the loop (holes not cut
/// out); and their total area.
struct LoopInterior
{
  Points points;
  std::vector<double> parameters;
  Triangles triangles;
  double area = 0.0;
};

LoopInterior loopInterior(const Points& input, const Points& innerPoints)
{
  Points loop = input;
  std::vector<double> s = arcParameters(input, 0);
  if (loop.rows() > distortionPoints)
  {
    if (Points samples = resample(input, distortionPoints); isSimple(samples))
    {
      // The samples' arc lengths along the input loop, which the map's images follow.
      loop = std::move(samples);
      s.resize(distortionPoints);
      for (int k = 0; k < distortionPoints; ++k)
      {
        s[k] = static_cast<double>(k) / distortionPoints;
      }
    }
  }
  const Eigen::Index n = loop.rows();
  LoopInterior interior;
  std::vector<Eigen::RowVector2d> points;
  for (Eigen::Index k = 0; k < n; ++k)
  {
    const double end = k + 1 < n ? s[k + 1] : 1.0;
    const int pieces = std::max(1, static_cast<int>(std::ceil((end - s[k]) * alignmentSamples)));
    for (int j = 0; j < pieces; ++j)
    {
      const double w = static_cast<double>(j) / pieces;
      points.push_back((1.0 - w) * loop.row(k) + w * loop.row((k + 1) % n));
      interior.parameters.push_back(s[k] + w * (end - s[k]));
    }
  }
  const Eigen::Index boundary = static_cast<Eigen::Index>(points.size());
  interior.points.resize(boundary + innerPoints.rows(), 2);
  for (Eigen::Index i = 0; i < boundary; ++i)
  {
    interior.points.row(i) = points[i];
  }
  interior.points.bottomRows(innerPoints.rows()) = innerPoints;
  std::vector<std::pair<int, int>> edges;
  for (int i = 0; i < boundary; ++i)
  {
    edges.emplace_back(i, static_cast<int>((i + 1) % boundary));
  }
  interior.triangles = constrainedDelaunay(interior.points, edges);
  for (Eigen::Index t = 0; t < interior.triangles.rows(); ++t)
  {
    const Eigen::RowVector2d a = interior.points.row(interior.triangles(t, 0));
    const Eigen::RowVector2d u = interior.points.row(interior.triangles(t, 1)) - a;
    const Eigen::RowVector2d v = interior.points.row(interior.triangles(t, 2)) - a;
    interior.area += 0.5 * (u(0) * v(1) - u(1) * v(0));
  }
  return interior;
}

/// How far the boundary map from interior's loop onto loop other (area otherArea), the point at
/// normalized arc length u going to other's point at u + shift and the inner points to
/// innerImages, is from a similarity over interior's triangles: the area-weighted mean of the
/// log of each triangle's symmetric Dirichlet energy density (|J|^2 + |J^-1|^2) / 4, J the
/// triangle's map with other scaled to interior's area (0 for a similarity; an inverted triangle
/// counts as invertedDistortion). Across a thin stroke the triangles join its two sides, so a map
/// that slides one side along the other, or a stroke's end along another's side, shows.
double mapDistortion(const LoopInterior& interior, const Points& other,
  const std::vector<double>& otherParameters, double otherArea, double shift,
  const Points& innerImages)
{
  const Eigen::Index boundary = static_cast<Eigen::Index>(interior.parameters.size());
  Points images(interior.points.rows(), 2);
  for (Eigen::Index i = 0; i < boundary; ++i)
  {
    const double u = interior.parameters[i] + shift;
    images.row(i) = pointAtParameter(other, 0, otherParameters, u - std::floor(u)).transpose();
  }
  images.bottomRows(innerImages.rows()) = innerImages;
  const double squaredScale = interior.area / otherArea;
  double distortion = 0.0;
  for (Eigen::Index t = 0; t < interior.triangles.rows(); ++t)
  {
    const Eigen::Vector3i tri = interior.triangles.row(t).transpose();
    Eigen::Matrix2d from, to;
    from << (interior.points.row(tri(1)) - interior.points.row(tri(0))).transpose(),
      (interior.points.row(tri(2)) - interior.points.row(tri(0))).transpose();
    to << (images.row(tri(1)) - images.row(tri(0))).transpose(),
      (images.row(tri(2)) - images.row(tri(0))).transpose();
    const double area = 0.5 * from.determinant();
    const Eigen::Matrix2d J = to * from.inverse();
    const double determinant = squaredScale * J.determinant();
    const double squaredNorm = squaredScale * J.squaredNorm();
    const double density =
      std::min(invertedDistortion, 0.25 * symmetricDirichletDensity(squaredNorm, determinant));
    distortion += area * std::log(density);
  }
  return distortion / interior.area;
}

/// The boundary map's distortion (mapDistortion, both ways) of two outer loops over their
/// interiors, inner anchor pairs sourcePoints and targetPoints (#A by 2 each) going to each
/// other, as a function of the cyclic shift k / distortionShifts (the normalized arc length on
/// target that point 0 of source goes to).
class ShiftDistortion
{
public:
  ShiftDistortion(const Points& source, const Points& target, const Points& sourcePoints,
    const Points& targetPoints)
    : loops{ &source, &target }
    , innerPoints{ &sourcePoints, &targetPoints }
    , interiors{ loopInterior(source, sourcePoints), loopInterior(target, targetPoints) }
    , parameters{ arcParameters(source, 0), arcParameters(target, 0) }
  {
  }

  double operator()(int k) const
  {
    const double shift = static_cast<double>(k) / distortionShifts;
    return mapDistortion(interiors[0], *loops[1], parameters[1], interiors[1].area, shift,
             *innerPoints[1]) +
      mapDistortion(interiors[1], *loops[0], parameters[0], interiors[0].area, 1.0 - shift,
        *innerPoints[0]);
  }

  /// The least distorted shift: every coarseShiftStep-th, then each around the best of those.
  int least() const
  {
    double best = std::numeric_limits<double>::infinity();
    int bestShift = 0;
    const auto consider = [&](int k) {
      const int wrapped = (k % distortionShifts + distortionShifts) % distortionShifts;
      if (const double distortion = (*this)(wrapped); distortion < best)
      {
        best = distortion;
        bestShift = wrapped;
      }
    };
    for (int k = 0; k < distortionShifts; k += coarseShiftStep)
    {
      consider(k);
    }
    const int coarse = bestShift;
    for (int k = coarse - coarseShiftStep + 1; k < coarse + coarseShiftStep; ++k)
    {
      consider(k);
    }
    return bestShift;
  }

private:
  const Points* loops[2];
  const Points* innerPoints[2];
  LoopInterior interiors[2];
  std::vector<double> parameters[2];
};

Points rotated(const Points& V, double angle)
{
  Eigen::Matrix2d R;
  R << std::cos(angle), -std::sin(angle), std::sin(angle), std::cos(angle);
  return V * R.transpose();
}

/// Index of the point of loop nearest normalized arc length u from point 0.
Eigen::Index nearestPointAt(const Points& loop, double u)
{
  const std::vector<double> s = arcParameters(loop, 0);
  Eigen::Index best = 0;
  double distance = 2.0;
  for (Eigen::Index k = 0; k < loop.rows(); ++k)
  {
    const double d = std::min(std::abs(s[k] - u), 1.0 - std::abs(s[k] - u));
    if (d < distance)
    {
      distance = d;
      best = k;
    }
  }
  return best;
}

struct AnchorPair
{
  Eigen::Index source;
  Eigen::Index target;
  int id;
};

/// A loop's corner: a point where it turns by more than cornerTurn, with its normalized arc
/// length from the loop's start and its signed turning angle (positive to the left).
struct Corner
{
  Eigen::Index point;
  double parameter;
  double turn;
};

/// The corners of loop, in order from point start.
std::vector<Corner> cornersOf(const Points& loop, Eigen::Index start)
{
  const Eigen::Index n = loop.rows();
  const std::vector<double> s = arcParameters(loop, start);
  std::vector<Corner> corners;
  for (Eigen::Index k = 0; k < n; ++k)
  {
    const Eigen::Index i = (start + k) % n;
    const Eigen::Vector2d in = (loop.row(i) - loop.row((i + n - 1) % n)).transpose();
    const Eigen::Vector2d out = (loop.row((i + 1) % n) - loop.row(i)).transpose();
    const double turn = std::atan2(in(0) * out(1) - in(1) * out(0), in.dot(out));
    if (std::abs(turn) > cornerTurn)
    {
      corners.push_back({ i, s[k], turn });
    }
  }
  return corners;
}

/// Corresponding corners of two loops whose points source 0 and target start correspond: the
/// sequence alignment (Needleman-Wunsch, unmatched corners free) that maximizes the sum over
/// matched pairs of 1 - (arc length apart / cornerReach)^2 - (turns apart / cornerTurnReach)^2,
/// pairs scoring below 0 never matched. Arc lengths run from those start points, so two corners
/// on either side of them are not paired. As anchors, they map a letter's stroke ends and
/// corners onto the other's where plain arc length would slide them along the outline (and
/// twist the map between the meshes).
std::vector<AnchorPair> matchCorners(const Points& source, const Points& target, Eigen::Index start)
{
  const std::vector<Corner> a = cornersOf(source, 0), b = cornersOf(target, start);
  const size_t m = a.size(), n = b.size();
  const auto score = [&](size_t i, size_t j) {
    const double apart = std::abs(a[i].parameter - b[j].parameter) / cornerReach;
    const double turns = (a[i].turn - b[j].turn) / cornerTurnReach;
    return 1.0 - apart * apart - turns * turns;
  };
  std::vector<std::vector<double>> best(m + 1, std::vector<double>(n + 1, 0.0));
  for (size_t i = 1; i <= m; ++i)
  {
    for (size_t j = 1; j <= n; ++j)
    {
      best[i][j] = std::max({ best[i - 1][j], best[i][j - 1],
        best[i - 1][j - 1] + std::max(0.0, score(i - 1, j - 1)) });
    }
  }
  std::vector<AnchorPair> matched;
  for (size_t i = m, j = n; i > 0 && j > 0;)
  {
    if (best[i][j] == best[i - 1][j])
    {
      --i;
    }
    else if (best[i][j] == best[i][j - 1])
    {
      --j;
    }
    else
    {
      matched.push_back({ a[i - 1].point, b[j - 1].point, -1 });
      --i;
      --j;
    }
  }
  return matched;
}

/// The points of loop from point start over count edges, as an open polyline.
Points segmentOf(const Points& loop, Eigen::Index start, Eigen::Index count)
{
  Points points(count + 1, 2);
  for (Eigen::Index k = 0; k <= count; ++k)
  {
    points.row(k) = loop.row((start + k) % loop.rows());
  }
  return points;
}

/// Normalized arc length at each point of an open polyline.
std::vector<double> polylineParameters(const Points& points)
{
  std::vector<double> s(static_cast<size_t>(points.rows()), 0.0);
  for (Eigen::Index k = 1; k < points.rows(); ++k)
  {
    s[k] = s[k - 1] + (points.row(k) - points.row(k - 1)).norm();
  }
  for (double& value : s)
  {
    value /= s.back();
  }
  return s;
}

Eigen::RowVector2d polylinePoint(const Points& points, const std::vector<double>& s, double u)
{
  const auto next = std::upper_bound(s.begin(), s.end(), u);
  const size_t k = std::clamp<size_t>((next - s.begin()) - 1, 0, s.size() - 2);
  const double w = (u - s[k]) / (s[k + 1] - s[k]);
  return (1.0 - w) * points.row(k) + w * points.row(k + 1);
}

void appendPoint(LoopPair& pair, const Eigen::RowVector2d& a, const Eigen::RowVector2d& b,
  bool aInput, bool bInput, int anchor)
{
  const Eigen::Index row = pair.source.rows();
  pair.source.conservativeResize(row + 1, 2);
  pair.target.conservativeResize(row + 1, 2);
  pair.source.row(row) = a;
  pair.target.row(row) = b;
  pair.sourceInput.push_back(aInput);
  pair.targetInput.push_back(bInput);
  pair.anchors.push_back(anchor);
}

LoopPair pairLoops(const Points& source, const Points& target, std::vector<AnchorPair> anchors)
{
  std::sort(anchors.begin(), anchors.end(),
    [](const AnchorPair& a, const AnchorPair& b) { return a.source < b.source; });
  LoopPair pair;
  for (size_t a = 0; a < anchors.size(); ++a)
  {
    const AnchorPair& from = anchors[a];
    const AnchorPair& to = anchors[(a + 1) % anchors.size()];
    const Eigen::Index ns = source.rows(), nt = target.rows();
    Eigen::Index sourceCount = (to.source - from.source + ns) % ns;
    Eigen::Index targetCount = (to.target - from.target + nt) % nt;
    if (anchors.size() == 1)
    {
      sourceCount = ns;
      targetCount = nt;
    }
    appendPoint(pair, source.row(from.source), target.row(from.target), true, true, from.id);
    appendMergedPolyline(segmentOf(source, from.source, sourceCount),
      segmentOf(target, from.target, targetCount), pair);
  }
  return pair;
}

/// The turn that best fits the target's side of a loop pair onto its source's side, both
/// normalized by their frames, for a correspondence that anchors make (not a shift): each pair
/// of points weighs its share of the loops' arc length, and the corresponding points
/// sourcePoints and targetPoints (#A by 2 each, normalized) a quarter as much together, as in
/// bestShift.
double pairedTurn(const LoopPair& pair, const Normalization& sourceFrame,
  const Normalization& targetFrame, const Points& sourcePoints, const Points& targetPoints)
{
  const Points p = normalized(pair.source, sourceFrame);
  const Points q = normalized(pair.target, targetFrame);
  const Eigen::Index n = p.rows();
  Eigen::VectorXd weights(n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    const Eigen::Index before = (i + n - 1) % n, after = (i + 1) % n;
    weights(i) = (p.row(after) - p.row(i)).norm() + (p.row(i) - p.row(before)).norm() +
      (q.row(after) - q.row(i)).norm() + (q.row(i) - q.row(before)).norm();
  }
  weights *= alignmentSamples / weights.sum();
  double dot = 0.0, crossSum = 0.0;
  const auto add = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, double weight) {
    dot += weight * a.dot(b);
    crossSum += weight * (b(0) * a(1) - b(1) * a(0));
  };
  for (Eigen::Index i = 0; i < n; ++i)
  {
    add(p.row(i), q.row(i), weights(i));
  }
  for (Eigen::Index i = 0; i < sourcePoints.rows(); ++i)
  {
    add(sourcePoints.row(i), targetPoints.row(i),
      pointWeight * alignmentSamples / static_cast<double>(sourcePoints.rows()));
  }
  return std::atan2(crossSum, dot);
}

} // namespace

void appendMergedPolyline(const Points& source, const Points& target, LoopPair& pair)
{
  const std::vector<double> ss = polylineParameters(source);
  const std::vector<double> ts = polylineParameters(target);
  const size_t sourceEnd = ss.size() - 1, targetEnd = ts.size() - 1;
  // Two points merge into one when they are closer than a third of the local spacing and
  // nothing of either polyline lies between them (so both stay in order).
  auto gap = [](const std::vector<double>& s, size_t k) {
    return std::min(s[k] - s[k - 1], s[k + 1] - s[k]);
  };
  size_t i = 1, j = 1;
  while (i < sourceEnd || j < targetEnd)
  {
    const double si = i < sourceEnd ? ss[i] : 2.0;
    const double tj = j < targetEnd ? ts[j] : 2.0;
    const bool mergeable = i < sourceEnd && j < targetEnd &&
      std::abs(si - tj) < std::min(gap(ss, i), gap(ts, j)) / 3.0 && ss[i + 1] > tj &&
      ts[j + 1] > si && ss[i - 1] < tj && ts[j - 1] < si;
    if (mergeable)
    {
      appendPoint(pair, source.row(i++), target.row(j++), true, true, -1);
    }
    else if (si < tj)
    {
      appendPoint(pair, source.row(i), polylinePoint(target, ts, si), true, false, -1);
      ++i;
    }
    else
    {
      appendPoint(pair, polylinePoint(source, ss, tj), target.row(j), false, true, -1);
      ++j;
    }
  }
}

Status correspondBoundaries(const Shape& source, const Shape& target,
  BoundaryCorrespondence& correspondence, SlitPlacement placement, bool withCorners,
  ShiftChoice shiftChoice)
{
  // Anchor id -> (loop, point) on each shape.
  using Location = std::pair<int, Eigen::Index>;
  std::map<int, Location> sourceAnchors, targetAnchors;
  for (const auto& [shape, anchors, name] :
    { std::tuple{ &source, &sourceAnchors, "source" }, std::tuple{ &target, &targetAnchors, "target" } })
  {
    for (size_t l = 0; l < shape->loops.size(); ++l)
    {
      for (size_t i = 0; i < shape->anchors[l].size(); ++i)
      {
        const int id = shape->anchors[l][i];
        if (id >= 0 && !anchors->emplace(id, Location(static_cast<int>(l), i)).second)
        {
          return failureOf("anchor id ", id, " appears twice on the ", name, " shape");
        }
      }
    }
    // Inner anchors are on "loop" -1.
    for (size_t a = 0; a < shape->innerAnchorIds.size(); ++a)
    {
      const int id = shape->innerAnchorIds[a];
      if (id < 0 || !anchors->emplace(id, Location(-1, static_cast<Eigen::Index>(a))).second)
      {
        return failureOf(id < 0 ? "a negative inner anchor id (" : "anchor id ", id,
          id < 0 ? ")" : " appears twice", " on the ", name, " shape");
      }
    }
  }
  for (const auto& [anchors, other, name] : { std::tuple{ &sourceAnchors, &targetAnchors, "source" },
         std::tuple{ &targetAnchors, &sourceAnchors, "target" } })
  {
    for (const auto& [id, location] : *anchors)
    {
      if (!other->count(id))
      {
        return failureOf("anchor id ", id, " is on the ", name, " shape only");
      }
    }
  }

  // Similarity alignment of the target to the source from the outer loops.
  const Normalization sourceFrame = normalization(source.loops[0]);
  const Normalization targetFrame = normalization(target.loops[0]);
  Points innerSource(0, 2), innerTarget(0, 2);
  for (const auto& [id, location] : sourceAnchors)
  {
    // (An anchor inside one shape only is reported below.)
    if (location.first < 0 && targetAnchors[id].first < 0)
    {
      const Eigen::Index row = innerSource.rows();
      innerSource.conservativeResize(row + 1, 2);
      innerTarget.conservativeResize(row + 1, 2);
      innerSource.row(row) = source.innerAnchors.row(location.second);
      innerTarget.row(row) = target.innerAnchors.row(targetAnchors[id].second);
    }
  }
  double angle = 0.0;
  double outerShift = bestShift(normalized(source.loops[0], sourceFrame),
    normalized(target.loops[0], targetFrame), true, angle, normalized(innerSource, sourceFrame),
    normalized(innerTarget, targetFrame), -1.0, shiftChoice == ShiftChoice::Unturned);
  correspondence.shiftGain = 0.0;
  const bool outerAnchored = std::any_of(sourceAnchors.begin(), sourceAnchors.end(),
    [](const auto& anchor) { return anchor.second.first == 0; });
  if (shiftChoice == ShiftChoice::LeastDistorted && !outerAnchored)
  {
    // The least distorted shift, and the rotation best at that shift.
    const ShiftDistortion distortion(source.loops[0], target.loops[0], innerSource, innerTarget);
    const int least = distortion.least();
    const int aligned =
      static_cast<int>(std::lround(outerShift * distortionShifts)) % distortionShifts;
    correspondence.shiftGain = distortion(aligned) - distortion(least);
    outerShift = bestShift(normalized(source.loops[0], sourceFrame),
      normalized(target.loops[0], targetFrame), true, angle, normalized(innerSource, sourceFrame),
      normalized(innerTarget, targetFrame), static_cast<double>(least) / distortionShifts);
  }
  correspondence.turn = angle;

  // Pair loops: by anchors where a hole has them, else by centroid position after alignment,
  // nearest pairs first.
  const size_t sourceLoops = source.loops.size(), targetLoops = target.loops.size();
  std::vector<int> partner(sourceLoops, -1);
  partner[0] = 0;
  std::vector<bool> taken(targetLoops, false);
  taken[0] = true;
  for (const auto& [id, location] : sourceAnchors)
  {
    const int other = targetAnchors[id].first;
    if ((location.first < 0) != (other < 0))
    {
      return failureOf("anchor id ", id, " is inside the ", location.first < 0 ? "source" : "target",
        " shape but on the boundary of the ", location.first < 0 ? "target" : "source");
    }
    if (location.first < 0)
    {
      continue;
    }
    if ((location.first == 0) != (other == 0))
    {
      return failureOf("anchor id ", id, " is on the outer loop of the ",
        location.first == 0 ? "source" : "target", " but on a hole of the ",
        location.first == 0 ? "target" : "source");
    }
    if ((partner[location.first] >= 0 && partner[location.first] != other) ||
      (partner[location.first] < 0 && taken[other]))
    {
      return failureOf("the anchors of one hole of the source lie on different holes of the "
                       "target, or those of two holes on one (anchor id ", id, ")");
    }
    partner[location.first] = other;
    taken[other] = true;
  }
  // Anchors on the outer loops make their correspondence: the holes are paired and slits placed
  // by the turn that fits it, whatever the shift choice (the best shift's turn can be half a
  // turn away from it, and holes then paired and slits placed as if the shapes were not turned
  // cost up to ten times the point budget).
  if (outerAnchored)
  {
    std::vector<AnchorPair> outer;
    for (const auto& [id, location] : sourceAnchors)
    {
      if (location.first == 0)
      {
        outer.push_back({ location.second, targetAnchors[id].second, id });
      }
    }
    angle = pairedTurn(pairLoops(source.loops[0], target.loops[0], outer), sourceFrame,
      targetFrame, normalized(innerSource, sourceFrame), normalized(innerTarget, targetFrame));
    correspondence.turn = angle;
  }
  // Maps from one shape's frame into the other's, by the alignment.
  const auto toSource = [&](const Points& loop) {
    return Points(
      (sourceFrame.scale * rotated(normalized(loop, targetFrame), angle)).rowwise() +
      sourceFrame.centroid.transpose());
  };
  const auto toTarget = [&](const Points& loop) {
    return Points(
      (targetFrame.scale * rotated(normalized(loop, sourceFrame), -angle)).rowwise() +
      targetFrame.centroid.transpose());
  };
  std::vector<Eigen::RowVector2d> alignedCentres(targetLoops);
  for (size_t g = 1; g < targetLoops; ++g)
  {
    alignedCentres[g] = toSource(target.loops[g]).colwise().mean();
  }
  std::vector<std::tuple<double, size_t, size_t>> distances;
  for (size_t h = 1; h < sourceLoops; ++h)
  {
    const Eigen::RowVector2d centre = source.loops[h].colwise().mean();
    for (size_t g = 1; g < targetLoops; ++g)
    {
      distances.emplace_back((alignedCentres[g] - centre).squaredNorm(), h, g);
    }
  }
  std::sort(distances.begin(), distances.end());
  for (const auto& [distance, h, g] : distances)
  {
    if (partner[h] < 0 && !taken[g])
    {
      partner[h] = static_cast<int>(g);
      taken[g] = true;
    }
  }

  correspondence.loops.clear();
  correspondence.cornerAnchors = 0;
  for (size_t l = 0; l < sourceLoops; ++l)
  {
    if (partner[l] < 0)
    {
      continue;
    }
    const Points& sourceLoop = source.loops[l];
    const Points& targetLoop = target.loops[partner[l]];
    std::vector<AnchorPair> anchors;
    for (const auto& [id, location] : sourceAnchors)
    {
      if (location.first == static_cast<int>(l))
      {
        anchors.push_back({ location.second, targetAnchors[id].second, id });
      }
    }
    if (anchors.empty())
    {
      // Holes: the target hole, already turned by the outer loops' rotation, is only shifted.
      double noTurn = 0.0;
      const double shift = l == 0 ? outerShift
                                  : bestShift(normalized(sourceLoop, sourceFrame),
                                      rotated(normalized(targetLoop, targetFrame), angle), false,
                                      noTurn);
      const Eigen::Index start = nearestPointAt(targetLoop, shift);
      if (withCorners)
      {
        anchors = matchCorners(sourceLoop, targetLoop, start);
        correspondence.cornerAnchors += static_cast<int>(anchors.size());
      }
      if (anchors.empty())
      {
        anchors = { { 0, start, -1 } };
      }
    }
    // Anchors must follow each other in the same cyclic order along both loops.
    std::sort(anchors.begin(), anchors.end(),
      [](const AnchorPair& a, const AnchorPair& b) { return a.source < b.source; });
    int descents = 0;
    for (size_t a = 0; a < anchors.size(); ++a)
    {
      descents += anchors[(a + 1) % anchors.size()].target < anchors[a].target ? 1 : 0;
    }
    if (anchors.size() > 2 && descents > 1)
    {
      return failureOf("anchors are in a different order along the boundary of the source and of "
                     "the target (loop ", l, ")");
    }
    correspondence.loops.push_back(pairLoops(sourceLoop, targetLoop, anchors));
  }

  // Holes of one shape only: each opens from a slit in the other. A spine takes one slit: a
  // shape that needs more has them placed as near their holes (the others squeezed beside a
  // spine meshed B -> S 5 times slower, and never better).
  correspondence.slits.clear();
  std::vector<SlitLoop> placed[2];
  int slitsNeeded[2] = { 0, 0 };
  for (size_t h = 1; h < sourceLoops; ++h)
  {
    slitsNeeded[1] += partner[h] < 0 ? 1 : 0;
  }
  for (size_t g = 1; g < targetLoops; ++g)
  {
    slitsNeeded[0] += taken[g] ? 0 : 1;
  }
  const auto pairWithSlit = [&](const Points& hole, int slitShape) {
    const Shape& host = slitShape == 0 ? source : target;
    SlitPairing pairing;
    pairing.loop = correspondence.loops.size();
    pairing.shape = slitShape;
    pairing.slit = placeSlit(host, slitShape == 0 ? toSource(hole) : toTarget(hole), placed[slitShape],
      placement == SlitPlacement::Spine && slitsNeeded[slitShape] > 1 ? SlitPlacement::NearestRoomy : placement);
    placed[slitShape].push_back(pairing.slit);
    // The hole as the slit has it (points may be added on its edges; its own exactly as given).
    const size_t n = pairing.slit.holePoints.size();
    Points withAdded(static_cast<Eigen::Index>(n), 2);
    std::vector<bool> own(n);
    for (size_t i = 0; i < n; ++i)
    {
      const auto [point, fraction] = pairing.slit.holePoints[i];
      own[i] = fraction == 0.0;
      withAdded.row(static_cast<Eigen::Index>(i)) = own[i]
        ? Eigen::RowVector2d(hole.row(point))
        : Eigen::RowVector2d((1.0 - fraction) * hole.row(point) + fraction * hole.row((point + 1) % hole.rows()));
    }
    LoopPair pair;
    pair.source = slitShape == 0 ? pairing.slit.open : withAdded;
    pair.target = slitShape == 0 ? withAdded : pairing.slit.open;
    pair.anchors.assign(n, -1);
    const std::vector<bool> slitPoints(n, false);
    pair.sourceInput = slitShape == 0 ? slitPoints : own;
    pair.targetInput = slitShape == 0 ? own : slitPoints;
    correspondence.loops.push_back(pair);
    correspondence.slits.push_back(pairing);
  };
  for (size_t h = 1; h < sourceLoops; ++h)
  {
    if (partner[h] < 0)
    {
      pairWithSlit(source.loops[h], 1);
    }
  }
  for (size_t g = 1; g < targetLoops; ++g)
  {
    if (!taken[g])
    {
      pairWithSlit(target.loops[g], 0);
    }
  }

  // Inner anchors: one-point loops, in the order of their ids.
  for (const auto& [id, location] : sourceAnchors)
  {
    if (location.first < 0)
    {
      LoopPair point;
      point.source = source.innerAnchors.row(location.second);
      point.target = target.innerAnchors.row(targetAnchors[id].second);
      point.anchors = { id };
      point.sourceInput = { false };
      point.targetInput = { false };
      correspondence.loops.push_back(point);
    }
  }
  return Status::success();
}
} // namespace strainmorph
