#include "MeshPairOptimization.h"

#include "MapRelaxation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>
#include <queue>
#include <set>
#include <utility>
#include <vector>

namespace strainmorph
{
namespace meshing
{
namespace
{
/// Whether vertex o lies strictly inside the circumcircle of the counter-clockwise triangle tri
/// at positions V (the in-circle determinant, relative to o).
bool insideCircumcircle(const Points& V, const Eigen::Vector3i& tri, int o)
{
  const Eigen::Vector2d a = (V.row(tri(0)) - V.row(o)).transpose();
  const Eigen::Vector2d b = (V.row(tri(1)) - V.row(o)).transpose();
  const Eigen::Vector2d c = (V.row(tri(2)) - V.row(o)).transpose();
  return a.squaredNorm() * cross(b, c) + b.squaredNorm() * cross(c, a) + c.squaredNorm() * cross(a, b) > 0.0;
}
} // namespace

bool flipped(const Eigen::Vector3i& s, const Eigen::Vector3i& t, const EdgeKey& edge,
  Eigen::Vector3i& a, Eigen::Vector3i& b)
{
  int ks = -1, kt = -1;
  for (int k = 0; k < 3; ++k)
  {
    if (s(k) != edge.first && s(k) != edge.second)
    {
      ks = k;
    }
    if (t(k) != edge.first && t(k) != edge.second)
    {
      kt = k;
    }
  }
  if (ks < 0 || kt < 0)
  {
    return false;
  }
  // s = (p, q, r) with r opposite; t contains (q, p, o).
  const int r = s(ks), p = s((ks + 1) % 3), q = s((ks + 2) % 3), o = t(kt);
  a = Eigen::Vector3i(r, p, o);
  b = Eigen::Vector3i(o, q, r);
  return true;
}

int flipPass(MeshPair& mesh, const std::set<EdgeKey>& fixed, bool improve, int maximumPasses)
{
  int flips = 0;
  // An edge refused for its two triangles alone is refused again while neither changes: a pass
  // after the first looks only at the edges of triangles the last pass flipped, and at those
  // refused for what else the last pass did, in edge order. The index of the edges is made
  // once and updated after each pass with the triangles it flipped (flips within a pass see
  // the index as it was at its start).
  EdgeIndex edges(mesh.triangles);
  std::vector<char> touched(mesh.triangles.size(), 0);
  // Flips keep the vertices where they are: a triangle's qualities hold until it flips.
  std::vector<Eigen::Vector2d> qualities(mesh.triangles.size(), Eigen::Vector2d::Constant(-1.0));
  std::vector<int> flippedLastPass; // triangle ids
  std::vector<EdgeKey> deferred;
  const auto addEdges = [](const Eigen::Vector3i& t, int id, std::vector<EdgeIndex::Entry>& to) {
    for (int k = 0; k < 3; ++k)
    {
      to.emplace_back(edgeKey(t(k), t((k + 1) % 3)), id);
    }
  };
  for (int pass = 0; pass < maximumPasses; ++pass)
  {
    int passFlips = 0;
    std::vector<EdgeKey> deferredNext;
    std::vector<int> flippedNow;
    std::vector<EdgeIndex::Entry> removed, added;
    // Looks at edge, with its triangles [first, last); wasDeferred: refused last pass for what
    // else that pass did.
    const auto consider = [&](const EdgeKey& edge, const EdgeIndex::Entry* first,
                            const EdgeIndex::Entry* last) {
      if (last - first != 2)
      {
        return;
      }
      const int owners[2] = { first[0].second, first[1].second };
      if (touched[owners[0]] || touched[owners[1]])
      {
        deferredNext.push_back(edge);
        return;
      }
      if (fixed.count(edge))
      {
        return;
      }
      const Eigen::Vector3i& s = mesh.triangles[owners[0]];
      const Eigen::Vector3i& t = mesh.triangles[owners[1]];
      const bool wasValid = mesh.valid(s) && mesh.valid(t);
      if (wasValid && !improve)
      {
        return;
      }
      Eigen::Vector3i a, b;
      if (!flipped(s, t, edge, a, b) || !mesh.valid(a) || !mesh.valid(b))
      {
        return;
      }
      if (wasValid)
      {
        // In the mesh holding the pair's smallest angle, a flip can raise that angle only if
        // the edge is not Delaunay there (a convex quadrilateral's Delaunay diagonal maximizes
        // the smallest angle; cocircular, both diagonals tie). The in-circle tests are cheaper
        // than the angles.
        const bool notDelaunay[2] = { insideCircumcircle(mesh.source, s, a(2)),
          insideCircumcircle(mesh.target, s, a(2)) };
        if (!notDelaunay[0] && !notDelaunay[1])
        {
          return;
        }
        for (const int owner : owners)
        {
          if (qualities[owner](0) < 0.0)
          {
            qualities[owner] = mesh.qualities(mesh.triangles[owner]);
          }
        }
        const Eigen::Vector2d smallest = qualities[owners[0]].cwiseMin(qualities[owners[1]]);
        if (!notDelaunay[smallest(0) <= smallest(1) ? 0 : 1])
        {
          return;
        }
        const double before = smallest.minCoeff() + 1e-9;
        if (mesh.quality(a) <= before || mesh.quality(b) <= before)
        {
          return;
        }
      }
      if (edges.contains(edgeKey(a(0), a(2))))
      {
        deferredNext.push_back(edge);
        return;
      }
      addEdges(s, owners[0], removed);
      addEdges(t, owners[1], removed);
      addEdges(a, owners[0], added);
      addEdges(b, owners[1], added);
      mesh.triangles[owners[0]] = a;
      mesh.triangles[owners[1]] = b;
      for (const int owner : owners)
      {
        touched[owner] = 1;
        qualities[owner] = Eigen::Vector2d::Constant(-1.0);
        flippedNow.push_back(owner);
      }
      ++passFlips;
    };
    if (pass == 0)
    {
      edges.forEachEdge(consider);
    }
    else
    {
      // The edges of the triangles flipped last pass and the deferred ones, in edge order.
      std::vector<EdgeKey> candidates = deferred;
      for (const int t : flippedLastPass)
      {
        const Eigen::Vector3i& tri = mesh.triangles[t];
        for (int k = 0; k < 3; ++k)
        {
          candidates.push_back(edgeKey(tri(k), tri((k + 1) % 3)));
        }
      }
      std::sort(candidates.begin(), candidates.end());
      candidates.erase(std::unique(candidates.begin(), candidates.end()), candidates.end());
      for (const EdgeKey& edge : candidates)
      {
        const auto [first, last] = edges.owners(edge);
        consider(edge, first, last);
      }
    }
    flips += passFlips;
    if (passFlips == 0)
    {
      break;
    }
    edges.replace(std::move(removed), std::move(added));
    for (const int t : flippedNow)
    {
      touched[t] = 0;
    }
    flippedLastPass.swap(flippedNow);
    deferred.swap(deferredNext);
  }
  return flips;
}

void smooth(Points& V, double minimumArea, const std::vector<Eigen::Vector3i>& triangles,
  const std::vector<char>& pinned, bool repair)
{
  const VertexLists<int> incident = incidentTriangles(static_cast<size_t>(V.rows()), triangles);
  for (int v = 0; v < V.rows(); ++v)
  {
    if (pinned[v])
    {
      continue;
    }
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    double before = 1.0;
    bool wasValid = true;
    int count = 0;
    for (const int t : incident[v])
    {
      const Eigen::Vector3i& tri = triangles[t];
      before = std::min(before, smallestAngleSine(V, tri(0), tri(1), tri(2)));
      wasValid = wasValid && triangleArea(V, tri(0), tri(1), tri(2)) > minimumArea;
      for (int k = 0; k < 3; ++k)
      {
        if (tri(k) != v)
        {
          centroid += V.row(tri(k)).transpose();
          ++count;
        }
      }
    }
    if (count == 0)
    {
      continue;
    }
    const Eigen::Vector2d old = V.row(v);
    V.row(v) = centroid / count;
    double after = 1.0;
    bool valid = true;
    for (const int t : incident[v])
    {
      const Eigen::Vector3i& tri = triangles[t];
      valid = valid && triangleArea(V, tri(0), tri(1), tri(2)) > minimumArea;
      after = std::min(after, smallestAngleSine(V, tri(0), tri(1), tri(2)));
    }
    if (!valid || ((wasValid || !repair) && after < before))
    {
      V.row(v) = old;
    }
  }
}

std::vector<Eigen::Vector2d> slideDirections(
  const Points& V, const std::vector<Eigen::Vector3i>& triangles, const std::vector<char>& slidable)
{
  const VertexLists<std::pair<int, int>> star = starCorners(static_cast<size_t>(V.rows()), triangles);
  std::vector<Eigen::Vector2d> slideDirection(static_cast<size_t>(V.rows()), Eigen::Vector2d::Zero());
  for (int v = 0; v < static_cast<int>(slidable.size()); ++v)
  {
    if (!slidable[v])
    {
      continue;
    }
    // Along the boundary the star's fan opens: its first corner after v that follows no other
    // corner of the star, and its last corner that no other one follows.
    int after = -1, before = -1;
    for (const auto& [a, b] : star[v])
    {
      const auto follows = [&](int x) {
        return std::any_of(star[v].begin(), star[v].end(), [&](const auto& o) { return o.second == x; });
      };
      const auto followed = [&](int x) {
        return std::any_of(star[v].begin(), star[v].end(), [&](const auto& o) { return o.first == x; });
      };
      after = !follows(a) ? a : after;
      before = !followed(b) ? b : before;
    }
    if (after < 0 || before < 0)
    {
      continue;
    }
    const Eigen::Vector2d a = V.row(before).transpose(), b = V.row(after).transpose();
    const Eigen::Vector2d p = V.row(v).transpose();
    const Eigen::Vector2d line = b - a;
    if (std::abs(cross(line, p - a)) <= 1e-9 * line.squaredNorm() && (p - a).dot(line) > 0.0 &&
      (b - p).dot(line) > 0.0)
    {
      slideDirection[v] = line.normalized();
    }
  }
  return slideDirection;
}

void relaxDistortion(Points& V, const Points& other, double minimumArea,
  const std::vector<Eigen::Vector3i>& triangles, const std::vector<char>& pinned,
  const std::vector<char>& slidable, int sweeps)
{
  constexpr double equilateral = 6.928203230275509; // 4 sqrt(3)
  constexpr double distortionPower = 12.0;            // the energy's q^12 below
  constexpr double settledDistortion = 1.3;           // stars whose q are all below stay
  // A move may change a triangle's share of the area by up to 10 times, or as much as it
  // already did: the morph pays for such changes (without the bound, 761 times on Z -> B).
  constexpr double allowedShareChange = 10.0;
  // A slide moves where the boundaries correspond, which the morph feels most: 3 times only (on
  // the letter pairs, 10 times left more frames unconverged and 1.5 times gained no angle).
  constexpr double allowedSlideShareChange = 3.0;
  constexpr int newtonSteps = 4;
  constexpr int halvings = 12;
  // Each incident triangle as the two other corners, in counter-clockwise order after v, and
  // its area in the other mesh.
  struct Corner
  {
    int a, b;
    double otherArea;
  };
  std::vector<double> otherAreas(triangles.size());
  double total = 0.0, otherTotal = 0.0;
  for (size_t t = 0; t < triangles.size(); ++t)
  {
    const Eigen::Vector3i& tri = triangles[t];
    otherAreas[t] = triangleArea(other, tri(0), tri(1), tri(2));
    total += triangleArea(V, tri(0), tri(1), tri(2));
    otherTotal += otherAreas[t];
  }
  const VertexLists<Corner> star(static_cast<size_t>(V.rows()), triangles, [&](size_t t, int k) {
    return Corner{ triangles[t]((k + 1) % 3), triangles[t]((k + 2) % 3), otherAreas[t] };
  });
  // The other mesh's total area over that of V; interior moves keep both, and so do slides.
  const double areaRatio = otherTotal / total;
  const std::vector<Eigen::Vector2d> slideDirection = slideDirections(V, triangles, slidable);
  // Star energy at p, with gradient, Hessian, largest q and largest factor of change of area
  // share (at least 1, either way) when asked; infinite once a triangle is too small or changes
  // its share by a factor above allowedChange.
  const auto energy = [&](int v, const Eigen::Vector2d& p, double allowedChange,
                        Eigen::Vector2d* gradient, Eigen::Matrix2d* hessian, double* worst,
                        double* shareChange) {
    double sum = 0.0;
    if (gradient)
    {
      gradient->setZero();
      hessian->setZero();
    }
    for (const auto& [a, b, otherArea] : star[v])
    {
      const Eigen::Vector2d qa = V.row(a).transpose(), qb = V.row(b).transpose();
      const double area = 0.5 * cross(qa - p, qb - p);
      if (area <= minimumArea)
      {
        return std::numeric_limits<double>::infinity();
      }
      const double ratio = area * areaRatio / std::max(otherArea, 1e-300);
      const double change = std::max(ratio, 1.0 / ratio);
      if (change > allowedChange)
      {
        return std::numeric_limits<double>::infinity();
      }
      if (shareChange)
      {
        *shareChange = std::max(*shareChange, change);
      }
      const double lengths = (qa - p).squaredNorm() + (qb - p).squaredNorm() + (qa - qb).squaredNorm();
      const double q = lengths / (equilateral * area);
      if (worst)
      {
        *worst = std::max(*worst, q);
      }
      const double q5 = q * q * q * q * q;
      sum += q5 * q5 * q * q;
      if (gradient)
      {
        const Eigen::Vector2d dLengths = 2.0 * (2.0 * p - qa - qb);
        const Eigen::Vector2d w = qa - qb;
        const Eigen::Vector2d dArea(0.5 * w(1), -0.5 * w(0));
        const Eigen::Vector2d dq = (dLengths * area - lengths * dArea) / (equilateral * area * area);
        const Eigen::Matrix2d ddq =
          (4.0 * Eigen::Matrix2d::Identity() * area * area -
            (dLengths * dArea.transpose() + dArea * dLengths.transpose()) * area +
            2.0 * lengths * dArea * dArea.transpose()) / (equilateral * area * area * area);
        *gradient += distortionPower * q5 * q5 * q * dq;
        *hessian += distortionPower * q5 * q5 * ((distortionPower - 1.0) * dq * dq.transpose() + q * ddq);
      }
    }
    return sum;
  };
  for (int sweep = 0; sweep < sweeps; ++sweep)
  {
    for (int v = 0; v < V.rows(); ++v)
    {
      const Eigen::Vector2d& slide = slideDirection[v];
      const bool slides = slide(0) != 0.0 || slide(1) != 0.0;
      if ((pinned[v] && !slides) || star[v].empty())
      {
        continue;
      }
      Eigen::Vector2d p = V.row(v).transpose();
      double worst = 0.0, shareChange = 0.0;
      const double unbounded = std::numeric_limits<double>::infinity();
      if (!std::isfinite(energy(v, p, unbounded, nullptr, nullptr, &worst, &shareChange)) ||
        worst < settledDistortion)
      {
        continue;
      }
      const double allowedChange = std::max(shareChange, slides ? allowedSlideShareChange : allowedShareChange);
      for (int step = 0; step < newtonSteps; ++step)
      {
        Eigen::Vector2d gradient;
        Eigen::Matrix2d hessian;
        const double current = energy(v, p, allowedChange, &gradient, &hessian, nullptr, nullptr);
        // The Hessian is positive semi-definite (q^12 is convex); solve it as a 2 x 2, or
        // along the boundary line for a sliding vertex.
        const double determinant = hessian(0, 0) * hessian(1, 1) - hessian(0, 1) * hessian(1, 0);
        const double curvature = slide.dot(hessian * slide);
        if (!(slides ? curvature > 0.0 : determinant > 0.0))
        {
          break;
        }
        const Eigen::Vector2d direction = slides
          ? Eigen::Vector2d(-slide.dot(gradient) / curvature * slide)
          : Eigen::Vector2d(-Eigen::Vector2d(hessian(1, 1) * gradient(0) - hessian(0, 1) * gradient(1),
                               hessian(0, 0) * gradient(1) - hessian(1, 0) * gradient(0)) /
              determinant);
        double alpha = 1.0;
        int halved = 0;
        double next = current;
        while (halved < halvings &&
          !((next = energy(v, p + alpha * direction, allowedChange, nullptr, nullptr, nullptr, nullptr)) < current))
        {
          alpha *= 0.5;
          ++halved;
        }
        if (halved == halvings)
        {
          break;
        }
        p += alpha * direction;
        if (current - next < 1e-3 * current)
        {
          break;
        }
      }
      V.row(v) = p.transpose();
    }
  }
}

int raiseSmallestAngles(Points& V, const Points& other, double minimumArea,
  const std::vector<Eigen::Vector3i>& triangles, const std::vector<char>& pinned, double goal)
{
  constexpr int directions = 8;
  constexpr int halvings = 3;
  constexpr int maximumSteps = 12;
  const VertexLists<int> incident = incidentTriangles(static_cast<size_t>(V.rows()), triangles);
  double totalArea = 0.0, otherTotalArea = 0.0;
  // The other mesh does not move: its triangles' areas once.
  std::vector<double> otherAreas(triangles.size());
  for (size_t t = 0; t < triangles.size(); ++t)
  {
    const Eigen::Vector3i& tri = triangles[t];
    totalArea += triangleArea(V, tri(0), tri(1), tri(2));
    otherAreas[t] = triangleArea(other, tri(0), tri(1), tri(2));
    otherTotalArea += otherAreas[t];
  }
  // The factor (at least 1, either way) between triangle t's area share in V and its share in
  // the other mesh.
  const auto shareChange = [&](int t, double area) {
    const double ratio = area * otherTotalArea / (totalArea * std::max(otherAreas[t], 1e-300));
    return std::max(ratio, 1.0 / ratio);
  };
  Eigen::Vector2d unit[directions];
  for (int d = 0; d < directions; ++d)
  {
    unit[d] = Eigen::Vector2d(std::cos(2.0 * pi * d / directions), std::sin(2.0 * pi * d / directions));
  }
  // The star's smallest angle sine with vertex v at p, or -1 when a triangle is too small or
  // changes its area share by more than allowedChange; evaluation stops (returning a value not
  // above floor) once a triangle is not above floor.
  const auto starQuality = [&](int v, const Eigen::Vector2d& p, double floor, double allowedChange) {
    V.row(v) = p.transpose();
    double quality = 1.0;
    for (const int t : incident[v])
    {
      const Eigen::Vector3i& tri = triangles[t];
      const double area = triangleArea(V, tri(0), tri(1), tri(2));
      if (area <= minimumArea || shareChange(t, area) > allowedChange)
      {
        return -1.0;
      }
      quality = std::min(quality, smallestAngleSine(V, tri(0), tri(1), tri(2)));
      if (quality <= floor)
      {
        return quality;
      }
    }
    return quality;
  };
  int moved = 0;
  for (int v = 0; v < V.rows(); ++v)
  {
    if (pinned[v] || incident[v].empty())
    {
      continue;
    }
    Eigen::Vector2d position = V.row(v).transpose();
    double allowedChange = 0.0;
    for (const int t : incident[v])
    {
      const Eigen::Vector3i& tri = triangles[t];
      allowedChange = std::max(allowedChange, shareChange(t, std::max(triangleArea(V, tri(0), tri(1), tri(2)), 1e-300)));
    }
    double best = starQuality(v, position, -1.0, allowedChange);
    if (best < 0.0 || best >= goal)
    {
      V.row(v) = position.transpose();
      continue;
    }
    double step = std::numeric_limits<double>::infinity();
    for (const int t : incident[v])
    {
      for (int k = 0; k < 3; ++k)
      {
        if (triangles[t](k) != v)
        {
          step = std::min(step, (V.row(triangles[t](k)) - position.transpose()).norm());
        }
      }
    }
    step *= 0.25;
    const Eigen::Vector2d start = position;
    for (int halved = 0, steps = 0; halved < halvings && steps < maximumSteps;)
    {
      Eigen::Vector2d bestCandidate = position;
      for (int d = 0; d < directions; ++d)
      {
        const Eigen::Vector2d candidate = position + step * unit[d];
        const double quality = starQuality(v, candidate, best + 1e-12, allowedChange);
        if (quality > best + 1e-12)
        {
          best = quality;
          bestCandidate = candidate;
        }
      }
      if (bestCandidate == position)
      {
        step *= 0.5;
        ++halved;
      }
      else
      {
        position = bestCandidate;
        ++steps;
      }
    }
    V.row(v) = position.transpose();
    moved += position != start ? 1 : 0;
  }
  return moved;
}

void optimizeMeshPair(MeshPair& mesh, const std::set<EdgeKey>& fixed, const std::vector<char>& pinned,
  const std::vector<char> (&slidable)[2], int passes, bool finish)
{
  for (int pass = 0; pass < passes; ++pass)
  {
    flipPass(mesh, fixed, true);
    relaxDistortion(mesh.source, mesh.target, mesh.sourceArea, mesh.triangles, pinned, slidable[0], 4);
    relaxDistortion(mesh.target, mesh.source, mesh.targetArea, mesh.triangles, pinned, slidable[1], 4);
    raiseSmallestAngles(
      mesh.source, mesh.target, mesh.sourceArea, mesh.triangles, pinned, targetMinimumAngleSine);
    raiseSmallestAngles(
      mesh.target, mesh.source, mesh.targetArea, mesh.triangles, pinned, targetMinimumAngleSine);
  }
  if (finish)
  {
    flipPass(mesh, fixed, true);
  }
}

int splitSharpTriangles(MeshPair& mesh, std::vector<int>& patchIds, std::set<EdgeKey>& borders,
  std::vector<char>& pinned, double smallest, Eigen::Index maximumSplits)
{
  const EdgeIndex edges(mesh.triangles);
  std::vector<std::pair<double, int>> sharp;
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
  {
    const double quality = mesh.quality(mesh.triangles[t]);
    if (quality < smallest)
    {
      sharp.emplace_back(quality, static_cast<int>(t));
    }
  }
  std::sort(sharp.begin(), sharp.end());
  std::vector<char> touched(mesh.triangles.size(), 0);
  std::vector<Eigen::Vector2d> midpoints[2];
  const int firstNew = static_cast<int>(mesh.source.rows());
  for (const auto& [quality, t] : sharp)
  {
    if (touched[t])
    {
      continue;
    }
    if (static_cast<Eigen::Index>(midpoints[0].size()) == maximumSplits)
    {
      break;
    }
    const Eigen::Vector3i tri = mesh.triangles[t];
    const Points& V = smallestAngleSine(mesh.source, tri(0), tri(1), tri(2)) <=
        smallestAngleSine(mesh.target, tri(0), tri(1), tri(2))
      ? mesh.source
      : mesh.target;
    const int longest = longestEdge(V, tri);
    const int a = tri(longest), b = tri((longest + 1) % 3);
    const EdgeKey edge = edgeKey(a, b);
    const auto [first, last] = edges.owners(edge);
    if (std::any_of(first, last, [&](const EdgeIndex::Entry& e) { return touched[e.second]; }))
    {
      continue;
    }
    const int m = firstNew + static_cast<int>(midpoints[0].size());
    midpoints[0].push_back(0.5 * (mesh.source.row(a) + mesh.source.row(b)).transpose());
    midpoints[1].push_back(0.5 * (mesh.target.row(a) + mesh.target.row(b)).transpose());
    pinned.push_back(last - first == 1 ? 1 : 0);
    for (auto entry = first; entry != last; ++entry)
    {
      Eigen::Vector3i& owner = mesh.triangles[entry->second];
      touched[entry->second] = 1;
      // owner = (u, w, c) counter-clockwise with edge u -> w; halves (u, m, c) and (m, w, c).
      int k = 0;
      while (!((owner(k) == a || owner(k) == b) && (owner((k + 1) % 3) == a || owner((k + 1) % 3) == b)))
      {
        ++k;
      }
      const int u = owner(k), w = owner((k + 1) % 3), c = owner((k + 2) % 3);
      owner = Eigen::Vector3i(u, m, c);
      mesh.triangles.emplace_back(m, w, c);
      patchIds.push_back(patchIds[entry->second]);
      touched.push_back(1);
    }
    if (borders.erase(edge))
    {
      borders.insert(edgeKey(a, m));
      borders.insert(edgeKey(m, b));
    }
  }
  const Eigen::Index added = static_cast<Eigen::Index>(midpoints[0].size());
  mesh.source.conservativeResize(firstNew + added, 2);
  mesh.target.conservativeResize(firstNew + added, 2);
  for (Eigen::Index k = 0; k < added; ++k)
  {
    mesh.source.row(firstNew + k) = midpoints[0][k].transpose();
    mesh.target.row(firstNew + k) = midpoints[1][k].transpose();
  }
  return static_cast<int>(added);
}

int collapsePass(MeshPair& mesh, std::vector<int>& patchIds, std::vector<char>& spare,
  std::vector<char>& settled, double maximumLength, std::vector<int>& survivors)
{
  const int vertexCount = static_cast<int>(mesh.source.rows());
  // Each list allocated once at its size (pushed to unsized, most took three allocations).
  std::vector<int> degree(static_cast<size_t>(vertexCount), 0);
  for (const Eigen::Vector3i& triangle : mesh.triangles)
  {
    for (int k = 0; k < 3; ++k)
    {
      ++degree[triangle(k)];
    }
  }
  std::vector<std::vector<int>> incident(static_cast<size_t>(vertexCount));
  for (int v = 0; v < vertexCount; ++v)
  {
    incident[v].reserve(static_cast<size_t>(degree[v]));
  }
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      incident[mesh.triangles[t](k)].push_back(static_cast<int>(t));
    }
  }
  const auto length = [&](int a, int b) {
    return (mesh.source.row(a) - mesh.source.row(b)).norm() / std::sqrt(mesh.sourceArea) +
      (mesh.target.row(a) - mesh.target.row(b)).norm() / std::sqrt(mesh.targetArea);
  };
  std::vector<char> removed(mesh.triangles.size(), 0), gone(static_cast<size_t>(vertexCount), 0);
  int collapses = 0;
  // Per vertex, reused: its star, its link's vertices (once each), and each link vertex's length
  // from it (for the sort, computed once). inLinkOf[w] is the last vertex whose link holds w;
  // seenBy[w] the last neighbour test that met w (tests are numbered), so that the vertices two
  // links share are counted without sorting either.
  std::vector<int> star, neighbours;
  std::vector<double> lengthFromV(static_cast<size_t>(vertexCount));
  std::vector<int> inLinkOf(static_cast<size_t>(vertexCount), -1);
  std::vector<int> seenBy(static_cast<size_t>(vertexCount), -1);
  int test = 0;
  // Triangles removed by earlier collapses leave the incidence lists as they are met.
  const auto dropRemoved = [&](std::vector<int>& triangles) {
    triangles.erase(std::remove_if(triangles.begin(), triangles.end(),
                      [&](int t) { return removed[t] != 0; }),
      triangles.end());
  };
  for (int v = 0; v < vertexCount; ++v)
  {
    if (!spare[v] || settled[v])
    {
      continue;
    }
    settled[v] = 1; // unless it collapses
    dropRemoved(incident[v]);
    star = incident[v];
    neighbours.clear();
    for (const int t : star)
    {
      for (int k = 0; k < 3; ++k)
      {
        const int w = mesh.triangles[t](k);
        if (w != v && inLinkOf[w] != v)
        {
          inLinkOf[w] = v;
          neighbours.push_back(w);
        }
      }
    }
    // An interior vertex's star closes: as many link vertices as triangles.
    if (neighbours.size() != star.size())
    {
      continue;
    }
    for (const int u : neighbours)
    {
      lengthFromV[u] = length(v, u);
    }
    // Shortest first (from the link in id order, which settles ties).
    std::sort(neighbours.begin(), neighbours.end());
    std::sort(neighbours.begin(), neighbours.end(),
      [&](int a, int b) { return lengthFromV[a] < lengthFromV[b]; });
    double before = -1.0; // the star's smallest angle, once a candidate needs it
    for (const int u : neighbours)
    {
      if ((mesh.source.row(u) - mesh.source.row(v)).norm() >= maximumLength ||
        (mesh.target.row(u) - mesh.target.row(v)).norm() >= maximumLength)
      {
        continue;
      }
      // An interior vertex's link is a cycle: u and v may share only the two vertices beside
      // their edge, else the collapse would pinch the mesh.
      ++test;
      int shared = 0;
      dropRemoved(incident[u]);
      for (const int t : incident[u])
      {
        for (int k = 0; k < 3; ++k)
        {
          const int w = mesh.triangles[t](k);
          if (w != u && inLinkOf[w] == v && seenBy[w] != test)
          {
            seenBy[w] = test;
            ++shared;
          }
        }
      }
      if (shared != 2)
      {
        continue;
      }
      if (before < 0.0)
      {
        before = 1.0;
        for (const int t : star)
        {
          before = std::min(before, mesh.quality(mesh.triangles[t]));
        }
      }
      // Every moved triangle valid in both meshes, and none sharper than the star was.
      bool acceptable = true;
      for (size_t i = 0; acceptable && i < star.size(); ++i)
      {
        Eigen::Vector3i moved = mesh.triangles[star[i]];
        if ((moved.array() == u).any())
        {
          continue;
        }
        for (int k = 0; k < 3; ++k)
        {
          moved(k) = moved(k) == v ? u : moved(k);
        }
        acceptable = mesh.valid(moved) && mesh.quality(moved) >= before;
      }
      if (!acceptable)
      {
        continue;
      }
      for (const int t : star)
      {
        Eigen::Vector3i& triangle = mesh.triangles[t];
        if ((triangle.array() == u).any())
        {
          removed[t] = 1;
          continue;
        }
        for (int k = 0; k < 3; ++k)
        {
          triangle(k) = triangle(k) == v ? u : triangle(k);
        }
        incident[u].push_back(t);
      }
      gone[v] = 1;
      ++collapses;
      // The stars of v's link changed: they and their neighbours are tried again.
      for (const int w : neighbours)
      {
        for (const int t : incident[w])
        {
          for (int k = 0; !removed[t] && k < 3; ++k)
          {
            settled[mesh.triangles[t](k)] = 0;
          }
        }
      }
      break;
    }
  }
  // Renumber: fixed vertices keep their ids, the remaining free ones close up.
  std::vector<int> newId(static_cast<size_t>(vertexCount));
  int next = 0;
  survivors.clear();
  for (int v = 0; v < vertexCount; ++v)
  {
    newId[v] = gone[v] ? -1 : next;
    if (!gone[v])
    {
      survivors.push_back(v);
      mesh.source.row(next) = mesh.source.row(v);
      mesh.target.row(next) = mesh.target.row(v);
      spare[next] = spare[v];
      settled[next] = settled[v];
      ++next;
    }
  }
  mesh.source.conservativeResize(next, 2);
  mesh.target.conservativeResize(next, 2);
  spare.resize(static_cast<size_t>(next));
  settled.resize(static_cast<size_t>(next));
  size_t kept = 0;
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
  {
    if (!removed[t])
    {
      for (int k = 0; k < 3; ++k)
      {
        mesh.triangles[kept](k) = newId[mesh.triangles[t](k)];
      }
      patchIds[kept++] = patchIds[t];
    }
  }
  mesh.triangles.resize(kept);
  patchIds.resize(kept);
  return collapses;
}

int untangle(Points& V, double minimumArea, const std::vector<Eigen::Vector3i>& triangles,
  const std::vector<char>& pinned)
{
  constexpr int sweeps = 4;
  const VertexLists<std::pair<int, int>> star = starCorners(static_cast<size_t>(V.rows()), triangles);
  int moved = 0;
  for (int sweep = 0; sweep < sweeps; ++sweep)
  {
    int movedInSweep = 0;
    for (int v = 0; v < V.rows(); ++v)
    {
      if (pinned[v])
      {
        continue;
      }
      const bool tangled = std::any_of(star[v].begin(), star[v].end(),
        [&](const std::pair<int, int>& e) { return triangleArea(V, v, e.first, e.second) <= minimumArea; });
      if (!tangled)
      {
        continue;
      }
      // The kernel: a box around the star clipped by each triangle's half-plane, where the
      // triangle (p, a, b) has more than minimumArea: cross(b - a, p - a) > 2 minimumArea.
      Eigen::Vector2d low = V.row(v).transpose(), high = low;
      for (const auto& [a, b] : star[v])
      {
        low = low.cwiseMin(V.row(a).transpose());
        high = high.cwiseMax(V.row(a).transpose());
      }
      std::vector<Eigen::Vector2d> kernel = { low, { high(0), low(1) }, high, { low(0), high(1) } };
      for (const auto& [a, b] : star[v])
      {
        const Eigen::Vector2d pa = V.row(a).transpose(), pb = V.row(b).transpose();
        const Eigen::Vector2d edge = pb - pa;
        const double margin = 2.0 * minimumArea;
        const auto side = [&](const Eigen::Vector2d& p) { return cross(edge, p - pa) - margin; };
        std::vector<Eigen::Vector2d> clipped;
        for (size_t k = 0; k < kernel.size(); ++k)
        {
          const Eigen::Vector2d& p = kernel[k];
          const Eigen::Vector2d& q = kernel[(k + 1) % kernel.size()];
          const double sp = side(p), sq = side(q);
          if (sp > 0.0)
          {
            clipped.push_back(p);
          }
          if ((sp > 0.0) != (sq > 0.0))
          {
            clipped.push_back(p + (q - p) * (sp / (sp - sq)));
          }
        }
        kernel.swap(clipped);
        if (kernel.size() < 3)
        {
          break;
        }
      }
      double area = 0.0;
      Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
      for (size_t k = 0; k + 2 < kernel.size(); ++k)
      {
        const double part = 0.5 * cross(kernel[k + 1] - kernel[0], kernel[k + 2] - kernel[0]);
        area += part;
        centroid += part * (kernel[0] + kernel[k + 1] + kernel[k + 2]) / 3.0;
      }
      if (kernel.size() < 3 || !(area > 0.0))
      {
        continue;
      }
      const Eigen::Vector2d old = V.row(v).transpose();
      V.row(v) = (centroid / area).transpose();
      if (std::any_of(star[v].begin(), star[v].end(),
            [&](const std::pair<int, int>& e) { return triangleArea(V, v, e.first, e.second) <= minimumArea; }))
      {
        V.row(v) = old.transpose(); // the kernel's rounding
        continue;
      }
      ++movedInSweep;
    }
    moved += movedInSweep;
    if (movedInSweep == 0)
    {
      break;
    }
  }
  return moved;
}
} // namespace meshing
} // namespace strainmorph
