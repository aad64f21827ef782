#include "IsomorphicMesh.h"

#include "BoundaryCorrespondence.h"
#include "Dissection.h"
#include "HelperThread.h"
#include "MapRelaxation.h"
#include "MeanValueEmbedding.h"
#include "MeshPair.h"
#include "MeshPairOptimization.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <functional>
#include <iterator>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <queue>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <utility>

namespace strainmorph
{
namespace
{
using namespace meshing;

const std::string meshingAborted = "meshing was aborted";
constexpr int maximumRefinementRounds = 40;
/// Refinement gives up when the points outnumber the patch boundary this many times.
constexpr size_t maximumGrowth = 12;
/// Refinement gives up after this many rounds without fewer inverted triangles than before.
constexpr int maximumStalledRounds = 15;
/// The coarsest lattice scale tried for a better angle once a mesh is within the point budget.
constexpr double maximumAngleScale = 2.0;
/// A coarser lattice's mesh replaces a finer one within the budget when its smallest angle is
/// larger by this factor.
constexpr double clearAngleGain = 1.25;
/// The outer loops are meshed again at their least distorted shift when its boundary map is less
/// distorted than the aligned shift's by this much (mean log energy density, ShiftChoice).
constexpr double clearShiftGain = 1.0;
/// Shapes that the aligned shift turns by more than this (radians, 45 degrees) are also meshed
/// at the unturned shift (ShiftChoice::Unturned; slits at their nearest roomy place, no corners
/// matched) when that turns them at least unturnedGain (30 degrees) less. Its meshes are kept
/// when within the point budget, at the angle target where the best of the others are (else
/// with at most a tenth less of their smallest angle: unturnedAngleLoss), and not clearly more
/// distorted: the morph then does not spin the shape.
constexpr double spinningTurn = 0.7853981633974483;
constexpr double unturnedGain = 0.5235987755982988;
constexpr double unturnedAngleLoss = 1.1;
/// Newton steps of the map relaxation (MapRelaxation.h) before the optimization.
constexpr int mapRelaxationSteps = 6;
/// Passes of flips and vertex moves of the optimization.
constexpr int optimizationPasses = 4;
/// The interior lattices of meshes with boundary points put back, at these times the interior
/// spacing, in turn while the meshes stay under the angle target: coarser ones leave more of
/// the point budget to the splits next to a dense boundary, finer ones suit shapes whose
/// interior uses the budget's points better.
constexpr std::array<double, 3> reinsertedLatticeScales = { 1.0, 1.5, 2.0 };
/// A shape with at least this share of its perimeter in edges much longer than its automatic
/// interior spacing is a coarse polygon (coarsePolygon).
constexpr double coarsePolygonShare = 0.25;
/// A coarse polygon's meshes sharper than the angle target are made again with its long
/// boundary edges split, and the lattice made, at this times the larger areaSpacing of the two
/// shapes (one spacing: 1.4, 1.7 and 2.0 each gave 38-41 of 108 pairs at 15 degrees, all
/// three in turn 42 for 1.7 times the time of one).
constexpr double polygonSpacingScale = 1.7;
/// Rounds of splitting triangles sharper than that.
constexpr int maximumAngleRounds = 6;
/// Collapse passes over the points of overlaid patch pairs (later passes remove few).
constexpr int maximumCollapsePasses = 4;
/// At most this many chords dissect the outer boundary.
constexpr int maximumChords = 6;
/// A chord is taken when it is shorter than this fraction of the boundary it cuts off.
constexpr double bottleneckRatio = 0.35;
/// Meshes over the point budget are made again with chords across bottlenecks of one shape
/// only: shorter than this fraction of the boundary they cut off in that shape, and than that
/// boundary in the other (a spiral's arm against a disc, which no chord of the disc matches).
constexpr double oneSidedBottleneckRatio = 0.15;
const std::string noOneSidedChord = "no bottleneck of one shape only";

/// Interior points of the source and the target shape.
using InteriorLattices = std::array<std::vector<Eigen::Vector2d>, 2>;

/// Hexagonal lattice points of spacing h inside shape, at least h/2 from its boundary; with
/// outerClearance finite, only those closer to it than that, and no corner points (a band along
/// the boundary).
std::vector<Eigen::Vector2d> latticePoints(const Shape& shape, double h,
  double outerClearance = std::numeric_limits<double>::infinity())
{
  Eigen::Vector2d lo = shape.loops[0].colwise().minCoeff();
  Eigen::Vector2d hi = shape.loops[0].colwise().maxCoeff();
  // Boundary edges bucketed on a grid of cell h for the clearance test.
  const int nx = std::max(1, static_cast<int>((hi(0) - lo(0)) / h) + 1);
  const int ny = std::max(1, static_cast<int>((hi(1) - lo(1)) / h) + 1);
  std::vector<std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>>> grid(
    static_cast<size_t>(nx * ny));
  auto cellOf = [&](const Eigen::Vector2d& p) {
    return Eigen::Array2i(std::clamp(static_cast<int>((p(0) - lo(0)) / h), 0, nx - 1),
      std::clamp(static_cast<int>((p(1) - lo(1)) / h), 0, ny - 1));
  };
  for (const Points& loop : shape.loops)
  {
    for (Eigen::Index i = 0; i < loop.rows(); ++i)
    {
      const Eigen::Vector2d a = loop.row(i), b = loop.row((i + 1) % loop.rows());
      const Eigen::Array2i ca = cellOf(a.cwiseMin(b)), cb = cellOf(a.cwiseMax(b));
      for (int x = ca(0); x <= cb(0); ++x)
      {
        for (int y = ca(1); y <= cb(1); ++y)
        {
          grid[x * ny + y].emplace_back(a, b);
        }
      }
    }
  }
  std::vector<Eigen::Vector2d> points;
  const double rowStep = h * std::sqrt(3.0) / 2.0;
  int row = 0;
  // Each row's crossings with the loops, sorted: a point is inside when an odd number of them
  // lie to its right (insideShape's even-odd rule and arithmetic, one pass over the edges per
  // row instead of per point).
  std::vector<double> crossings;
  for (double y = lo(1) + 0.5 * rowStep; y < hi(1); y += rowStep, ++row)
  {
    crossings.clear();
    for (const Points& loop : shape.loops)
    {
      for (Eigen::Index i = 0, j = loop.rows() - 1; i < loop.rows(); j = i++)
      {
        const double yi = loop(i, 1), yj = loop(j, 1);
        if ((yi > y) != (yj > y))
        {
          crossings.push_back(loop(j, 0) + (y - yj) * (loop(i, 0) - loop(j, 0)) / (yi - yj));
        }
      }
    }
    std::sort(crossings.begin(), crossings.end());
    for (double x = lo(0) + (row % 2 ? 0.5 * h : 0.0) + 0.25 * h; x < hi(0); x += h)
    {
      const Eigen::Vector2d p(x, y);
      if ((crossings.end() - std::upper_bound(crossings.begin(), crossings.end(), x)) % 2 == 0)
      {
        continue;
      }
      const Eigen::Array2i c = cellOf(p);
      bool clear = true, near = !std::isfinite(outerClearance);
      for (int gx = std::max(0, c(0) - 1); gx <= std::min(nx - 1, c(0) + 1) && clear; ++gx)
      {
        for (int gy = std::max(0, c(1) - 1); gy <= std::min(ny - 1, c(1) + 1) && clear; ++gy)
        {
          for (const auto& [a, b] : grid[gx * ny + gy])
          {
            const double distance = segmentDistance(p, a, b);
            near = near || distance < outerClearance;
            if (distance < 0.5 * h)
            {
              clear = false;
              break;
            }
          }
        }
      }
      if (clear && near)
      {
        points.push_back(p);
      }
    }
  }
  // The paper's inner points near concave corners: one on the bisector of each reflex angle,
  // which keeps the mapped-back triangles there from folding.
  auto clearance = [&](const Eigen::Vector2d& p) {
    double nearest = std::numeric_limits<double>::infinity();
    const Eigen::Array2i c = cellOf(p);
    for (int gx = std::max(0, c(0) - 1); gx <= std::min(nx - 1, c(0) + 1); ++gx)
    {
      for (int gy = std::max(0, c(1) - 1); gy <= std::min(ny - 1, c(1) + 1); ++gy)
      {
        for (const auto& [a, b] : grid[gx * ny + gy])
        {
          nearest = std::min(nearest, segmentDistance(p, a, b));
        }
      }
    }
    return nearest;
  };
  for (size_t l = 0; l < shape.loops.size() && !std::isfinite(outerClearance); ++l)
  {
    const Points& loop = shape.loops[l];
    const Eigen::Index n = loop.rows();
    for (Eigen::Index i = 0; i < n; ++i)
    {
      const Eigen::Vector2d v = loop.row(i);
      const Eigen::Vector2d in = v - loop.row((i + n - 1) % n).transpose();
      const Eigen::Vector2d out = loop.row((i + 1) % n).transpose() - v;
      if (cross(in, out) >= 0.0)
      {
        continue; // convex for the domain on the left
      }
      const Eigen::Vector2d bisector =
        (Eigen::Vector2d(-in(1), in(0)).normalized() + Eigen::Vector2d(-out(1), out(0)).normalized())
          .normalized();
      const double d = 0.5 * std::min({ in.norm(), out.norm(), h });
      const Eigen::Vector2d p = v + d * bisector;
      if (!insideShape(shape, p) || clearance(p) < 0.4 * d)
      {
        continue;
      }
      points.erase(std::remove_if(points.begin(), points.end(),
                     [&](const Eigen::Vector2d& q) { return (q - p).norm() < 0.6 * h; }),
        points.end());
      points.push_back(p);
    }
  }
  return points;
}

/// The shape position of disk-embedding point p: barycentric interpolation of the disk
/// triangle that contains it.
Eigen::Vector2d mapBack(const TriangleLocator& locator, const Disk& disk, const Eigen::Vector2d& p)
{
  // A point outside the embedding by rounding only gets the nearest triangle's clamped
  // coordinates, which is as good.
  Eigen::Vector3d w;
  locator.locate(p, w);
  const int t = locator.lastTriangle();
  Eigen::Vector2d q = Eigen::Vector2d::Zero();
  for (int k = 0; k < 3; ++k)
  {
    q += w(k) * disk.vertices.row(disk.triangles(t, k)).transpose();
  }
  return q;
}

/// The mean length of the shape's boundary edges.
double boundarySpacing(const Shape& shape)
{
  double perimeter = 0.0;
  Eigen::Index count = 0;
  for (const Points& loop : shape.loops)
  {
    perimeter += polygonPerimeter(loop);
    count += loop.rows();
  }
  return perimeter / static_cast<double>(count);
}

/// The spacing of a hexagonal lattice with as many points in the shape as its boundary has.
double areaSpacing(const Shape& shape)
{
  double area = 0.0;
  Eigen::Index count = 0;
  for (const Points& loop : shape.loops)
  {
    area += polygonArea(loop); // holes are clockwise: they subtract
    count += loop.rows();
  }
  // A hexagonal lattice of spacing h has one point per 0.866 h^2.
  return std::sqrt(std::abs(area) / (0.866 * static_cast<double>(count)));
}

/// Interior point spacing for a shape: the requested one, else about as many interior points
/// as boundary points, never finer than the boundary spacing.
double interiorSpacing(const Shape& shape, double requested)
{
  return requested > 0.0 ? requested : std::max(boundarySpacing(shape), areaSpacing(shape));
}

/// Whether at least coarsePolygonShare of the shape's perimeter lies in edges longer than
/// twice its areaSpacing: a polygon with few points (letters of straight strokes, CAD
/// outlines), whose automatic lattice is as coarse as its edges are long.
bool coarsePolygon(const Shape& shape)
{
  const double longEdge = 2.0 * areaSpacing(shape);
  double perimeter = 0.0;
  double inLongEdges = 0.0;
  for (const Points& loop : shape.loops)
  {
    for (Eigen::Index i = 0; i < loop.rows(); ++i)
    {
      const double length = (loop.row((i + 1) % loop.rows()) - loop.row(i)).norm();
      perimeter += length;
      inLongEdges += length > longEdge ? length : 0.0;
    }
  }
  return inLongEdges >= coarsePolygonShare * perimeter;
}

/// Splits each boundary edge of the loop pairs longer than length in either shape into equal
/// pieces no longer than that, in both shapes alike (and on a slit's open and closed loop with
/// its pair): at a requested density finer than the input points, triangles along a long
/// boundary edge would otherwise be slivers. The points added lie on the edges, so both
/// boundaries keep their shapes; they are no input points and no anchors.
void splitLongBoundaryEdges(BoundaryCorrespondence& correspondence, double length)
{
  for (size_t l = 0; l < correspondence.loops.size(); ++l)
  {
    LoopPair& pair = correspondence.loops[l];
    const Eigen::Index n = pair.source.rows();
    if (n < 2)
    {
      continue; // an inner anchor
    }
    SlitLoop* slit = nullptr;
    for (SlitPairing& pairing : correspondence.slits)
    {
      slit = pairing.loop == l ? &pairing.slit : slit;
    }
    std::vector<Points*> loops = { &pair.source, &pair.target };
    if (slit)
    {
      loops.push_back(&slit->open);
      loops.push_back(&slit->closed);
    }
    // The pieces of each edge first, so that the split loops are allocated once.
    std::vector<int> pieces(static_cast<size_t>(n));
    Eigen::Index total = 0;
    for (Eigen::Index i = 0; i < n; ++i)
    {
      const Eigen::Index j = (i + 1) % n;
      const double longest = std::max((pair.source.row(j) - pair.source.row(i)).norm(),
        (pair.target.row(j) - pair.target.row(i)).norm());
      pieces[i] = std::max(1, static_cast<int>(std::ceil(longest / length)));
      total += pieces[i];
    }
    std::vector<Points> split(loops.size(), Points(total, 2));
    std::vector<int> anchors;
    std::vector<bool> sourceInput, targetInput;
    for (Eigen::Index i = 0, row = 0; i < n; ++i)
    {
      const Eigen::Index j = (i + 1) % n;
      for (int k = 0; k < pieces[i]; ++k, ++row)
      {
        const double f = static_cast<double>(k) / pieces[i];
        for (size_t m = 0; m < loops.size(); ++m)
        {
          split[m].row(row) = (1.0 - f) * loops[m]->row(i) + f * loops[m]->row(j);
        }
        anchors.push_back(k == 0 ? pair.anchors[i] : -1);
        sourceInput.push_back(k == 0 && pair.sourceInput[i]);
        targetInput.push_back(k == 0 && pair.targetInput[i]);
      }
    }
    for (size_t m = 0; m < loops.size(); ++m)
    {
      *loops[m] = std::move(split[m]);
    }
    pair.anchors = std::move(anchors);
    pair.sourceInput = std::move(sourceInput);
    pair.targetInput = std::move(targetInput);
  }
}

/// A point of the merged triangulation in the n-gon, with its position in each shape.
struct NgonPoint
{
  Eigen::Vector2d disk;
  Eigen::Vector2d position[2];
  /// Final vertex id for boundary and cut points, -1 for interior points.
  int finalId = -1;
};

/// The overlay of both patch meshes in the n-gon: every edge of both embeddings kept, crossings
/// added as vertices. Each overlay triangle lies in one triangle of each embedding, whose affine
/// map back keeps it positive, so both meshes come back valid (with more points than the
/// merge makes). points gets the walk (its first walkLength entries, kept), then the used
/// interior and crossing points; ngonMesh the triangles over them.
void overlayPatchPair(const Disk (&disks)[2], const Points (&embeddings)[2],
  const TriangleLocator (&locators)[2], size_t walkLength, std::vector<NgonPoint>& points,
  MeshPair& ngonMesh)
{
  points.resize(walkLength);
  std::vector<NgonPoint> candidates = points;
  std::vector<int> overlayId[2];
  for (int s = 0; s < 2; ++s)
  {
    overlayId[s].assign(disks[s].original.size(), -1);
    for (size_t k = 0; k < walkLength; ++k)
    {
      overlayId[s][disks[s].walk[k]] = static_cast<int>(k);
    }
    for (size_t v = 0; v < disks[s].original.size(); ++v)
    {
      if (overlayId[s][v] < 0)
      {
        overlayId[s][v] = static_cast<int>(candidates.size());
        NgonPoint p;
        p.disk = embeddings[s].row(static_cast<Eigen::Index>(v));
        p.position[s] = disks[s].vertices.row(static_cast<Eigen::Index>(v));
        p.position[1 - s] = mapBack(locators[1 - s], disks[1 - s], p.disk);
        candidates.push_back(p);
      }
    }
  }
  Points V(static_cast<Eigen::Index>(candidates.size()), 2);
  for (size_t k = 0; k < candidates.size(); ++k)
  {
    V.row(static_cast<Eigen::Index>(k)) = candidates[k].disk.transpose();
  }
  std::vector<std::pair<int, int>> edges;
  for (int s = 0; s < 2; ++s)
  {
    for (Eigen::Index t = 0; t < disks[s].triangles.rows(); ++t)
    {
      for (int k = 0; k < 3; ++k)
      {
        const int a = overlayId[s][disks[s].triangles(t, k)];
        const int b = overlayId[s][disks[s].triangles(t, (k + 1) % 3)];
        edges.emplace_back(std::min(a, b), std::max(a, b));
      }
    }
  }
  std::sort(edges.begin(), edges.end());
  edges.erase(std::unique(edges.begin(), edges.end()), edges.end());
  const Triangles triangles = overlayTriangulation(V, edges);
  for (Eigen::Index v = static_cast<Eigen::Index>(candidates.size()); v < V.rows(); ++v)
  {
    NgonPoint p;
    p.disk = V.row(v);
    for (int s = 0; s < 2; ++s)
    {
      p.position[s] = mapBack(locators[s], disks[s], p.disk);
    }
    candidates.push_back(p);
  }
  // Keep the points the triangles use (a repeated point is used once).
  std::vector<int> kept(candidates.size(), -1);
  for (size_t k = 0; k < walkLength; ++k)
  {
    kept[k] = static_cast<int>(k);
  }
  ngonMesh.triangles.clear();
  for (Eigen::Index t = 0; t < triangles.rows(); ++t)
  {
    Eigen::Vector3i triangle;
    for (int k = 0; k < 3; ++k)
    {
      int& id = kept[triangles(t, k)];
      if (id < 0)
      {
        id = static_cast<int>(points.size());
        points.push_back(candidates[triangles(t, k)]);
      }
      triangle(k) = id;
    }
    ngonMesh.triangles.push_back(triangle);
  }
  ngonMesh.source.resize(static_cast<Eigen::Index>(points.size()), 2);
  ngonMesh.target.resize(static_cast<Eigen::Index>(points.size()), 2);
  for (size_t k = 0; k < points.size(); ++k)
  {
    ngonMesh.source.row(static_cast<Eigen::Index>(k)) = points[k].position[0].transpose();
    ngonMesh.target.row(static_cast<Eigen::Index>(k)) = points[k].position[1].transpose();
  }
  flipPass(ngonMesh, {}, false);
}

/// Meshes one pair of corresponding patches (disks with the same boundary walk of final ids):
/// both parameterized onto one regular n-gon, their interior points merged and triangulated
/// there, mapped back, and repaired. New interior vertices are appended to positions (one
/// array per shape, indexed by final id); triangles (final ids) to triangles. overlaid tells
/// whether refinement failed and the patch pair was overlaid instead.
Status meshPatchPair(const Disk (&disks)[2], const IsomorphicMeshOptions& options,
  const double (&areaScale)[2], std::vector<Eigen::Vector2d> (&positions)[2],
  std::vector<Eigen::Vector3i>& triangles, bool& overlaid, HelperThread* helper)
{
  overlaid = false;
  Points embeddings[2];
  forBothShapes(helper, [&](int s) {
    embeddings[s] = meanValueEmbedding(disks[s].vertices, disks[s].triangles, disks[s].walk);
  });
  for (int s = 0; s < 2; ++s)
  {
    int folded = 0;
    for (Eigen::Index t = 0; t < disks[s].triangles.rows(); ++t)
    {
      const auto tri = disks[s].triangles.row(t);
      folded += triangleArea(embeddings[s], tri(0), tri(1), tri(2)) > 0.0 ? 0 : 1;
    }
    if (!embeddings[s].allFinite() || folded > 0)
    {
      return failureOf("internal error: the mean-value parameterization of a ",
        s == 0 ? "source" : "target", " patch folds ", folded, " of its ",
        disks[s].triangles.rows(), " triangles");
    }
  }
  std::vector<char> onWalk[2];
  for (int s = 0; s < 2; ++s)
  {
    onWalk[s].assign(disks[s].original.size(), 0);
    for (const int v : disks[s].walk)
    {
      onWalk[s][v] = 1;
    }
  }
  // The n-gon point set: the shared boundary walk, then the interior points of both shapes,
  // merging pairs closer than the threshold.
  std::vector<NgonPoint> points;
  const size_t walkLength = disks[0].walk.size();
  for (size_t k = 0; k < walkLength; ++k)
  {
    NgonPoint p;
    p.disk = embeddings[0].row(disks[0].walk[k]);
    p.finalId = disks[0].original[disks[0].walk[k]];
    for (int s = 0; s < 2; ++s)
    {
      p.position[s] = disks[s].vertices.row(disks[s].walk[k]);
    }
    points.push_back(p);
  }
  const TriangleLocator locators[2] = { TriangleLocator(embeddings[0], disks[0].triangles),
    TriangleLocator(embeddings[1], disks[1].triangles) };
  std::vector<NgonPoint> interior[2];
  for (int s = 0; s < 2; ++s)
  {
    for (Eigen::Index v = 0; v < static_cast<Eigen::Index>(disks[s].original.size()); ++v)
    {
      if (onWalk[s][v])
      {
        continue;
      }
      NgonPoint p;
      p.disk = embeddings[s].row(v);
      p.position[s] = disks[s].vertices.row(v);
      p.position[1 - s] = mapBack(locators[1 - s], disks[1 - s], p.disk);
      interior[s].push_back(p);
    }
  }
  {
    // Nearest source point of each target point, through a grid over the unit disk.
    const int cells = std::max(1, static_cast<int>(std::sqrt(static_cast<double>(interior[0].size()))));
    std::vector<std::vector<int>> grid(static_cast<size_t>(cells * cells));
    auto cellOf = [cells](const Eigen::Vector2d& p) {
      return Eigen::Array2i(std::clamp(static_cast<int>((p(0) + 1.0) * 0.5 * cells), 0, cells - 1),
        std::clamp(static_cast<int>((p(1) + 1.0) * 0.5 * cells), 0, cells - 1));
    };
    for (size_t i = 0; i < interior[0].size(); ++i)
    {
      const Eigen::Array2i c = cellOf(interior[0][i].disk);
      grid[c(0) * cells + c(1)].push_back(static_cast<int>(i));
    }
    auto nearest = [&](const Eigen::Vector2d& p, int skip, double& distance) {
      const Eigen::Array2i c = cellOf(p);
      int best = -1;
      distance = std::numeric_limits<double>::infinity();
      for (int ring = 0; ring < cells && (best < 0 || ring <= 2); ++ring)
      {
        for (int x = std::max(0, c(0) - ring); x <= std::min(cells - 1, c(0) + ring); ++x)
        {
          for (int y = std::max(0, c(1) - ring); y <= std::min(cells - 1, c(1) + ring); ++y)
          {
            for (const int i : grid[x * cells + y])
            {
              const double d = (interior[0][i].disk - p).norm();
              if (i != skip && d < distance)
              {
                distance = d;
                best = i;
              }
            }
          }
        }
      }
      return best;
    };
    std::vector<char> mergedSource(interior[0].size(), 0);
    for (NgonPoint& p : interior[1])
    {
      double distance, spacing;
      const int i = nearest(p.disk, -1, distance);
      if (i < 0 || mergedSource[i])
      {
        points.push_back(p);
        continue;
      }
      nearest(interior[0][i].disk, i, spacing);
      if (distance < options.mergeThreshold * spacing)
      {
        mergedSource[i] = 1;
        NgonPoint m;
        m.disk = 0.5 * (p.disk + interior[0][i].disk);
        for (int s = 0; s < 2; ++s)
        {
          m.position[s] = mapBack(locators[s], disks[s], m.disk);
        }
        points.push_back(m);
      }
      else
      {
        points.push_back(p);
      }
    }
    for (size_t i = 0; i < interior[0].size(); ++i)
    {
      if (!mergedSource[i])
      {
        points.push_back(interior[0][i]);
      }
    }
  }

  // Triangulate in the n-gon, map back, repair by flips, else add points and redo.
  std::vector<std::pair<int, int>> ngonEdges;
  for (size_t k = 0; k < walkLength; ++k)
  {
    ngonEdges.emplace_back(static_cast<int>(k), static_cast<int>((k + 1) % walkLength));
  }
  MeshPair ngonMesh;
  std::vector<int> invalid;
  size_t previousInvalid = std::numeric_limits<size_t>::max();
  size_t fewestInvalid = previousInvalid;
  int stalledRounds = 0;
  // Each round's points are those of the round before and more: they grow one triangulation.
  std::optional<GrowingTriangulation> ngonTriangulation;
  for (int round = 0; round < maximumRefinementRounds; ++round)
  {
    Points disk(static_cast<Eigen::Index>(points.size()), 2);
    ngonMesh.source.resize(disk.rows(), 2);
    ngonMesh.target.resize(disk.rows(), 2);
    for (size_t k = 0; k < points.size(); ++k)
    {
      disk.row(static_cast<Eigen::Index>(k)) = points[k].disk.transpose();
      ngonMesh.source.row(static_cast<Eigen::Index>(k)) = points[k].position[0].transpose();
      ngonMesh.target.row(static_cast<Eigen::Index>(k)) = points[k].position[1].transpose();
    }
    ngonMesh.sourceArea = areaScale[0];
    ngonMesh.targetArea = areaScale[1];
    if (ngonTriangulation)
    {
      ngonTriangulation->insert(disk);
    }
    else
    {
      ngonTriangulation.emplace(disk, ngonEdges);
    }
    const Triangles triangles = ngonTriangulation->triangles();
    ngonMesh.triangles.clear();
    for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    {
      ngonMesh.triangles.emplace_back(triangles.row(t).transpose());
    }
    flipPass(ngonMesh, {}, false);
    // Interior points may leave their mean-value places: each shape's own stars untangled.
    std::vector<char> walk(points.size(), 0);
    std::fill(walk.begin(), walk.begin() + static_cast<std::ptrdiff_t>(walkLength), 1);
    if (untangle(ngonMesh.source, areaScale[0], ngonMesh.triangles, walk) +
        untangle(ngonMesh.target, areaScale[1], ngonMesh.triangles, walk) > 0)
    {
      for (size_t k = walkLength; k < points.size(); ++k)
      {
        points[k].position[0] = ngonMesh.source.row(static_cast<Eigen::Index>(k)).transpose();
        points[k].position[1] = ngonMesh.target.row(static_cast<Eigen::Index>(k)).transpose();
      }
      flipPass(ngonMesh, {}, false);
    }
    invalid.clear();
    for (size_t t = 0; t < ngonMesh.triangles.size(); ++t)
    {
      if (!ngonMesh.valid(ngonMesh.triangles[t]))
      {
        invalid.push_back(static_cast<int>(t));
      }
    }
    if (invalid.empty())
    {
      break;
    }
    // Split the longest n-gon edge of each inverted triangle at its midpoint (once per edge);
    // when that stops reducing the inverted triangles, add their centroids instead.
    const bool centroids = invalid.size() >= previousInvalid;
    stalledRounds = invalid.size() < fewestInvalid ? 0 : stalledRounds + 1;
    fewestInvalid = std::min(fewestInvalid, invalid.size());
    previousInvalid = invalid.size();
    if (stalledRounds == maximumStalledRounds)
    {
      break;
    }
    std::set<EdgeKey> split;
    for (const int t : invalid)
    {
      const Eigen::Vector3i& tri = ngonMesh.triangles[t];
      const int longest = longestEdge(disk, tri);
      const int a = tri(longest), b = tri((longest + 1) % 3);
      if (!split.insert(edgeKey(a, b)).second)
      {
        continue;
      }
      NgonPoint p;
      p.disk = 0.5 * (disk.row(a) + disk.row(b)).transpose();
      // A boundary chord's midpoint would lie outside the shape: use the centroid there too.
      const bool chord = a < static_cast<int>(walkLength) && b < static_cast<int>(walkLength) &&
        (std::abs(a - b) == 1 || std::abs(a - b) == static_cast<int>(walkLength) - 1);
      if (centroids || chord)
      {
        p.disk = (disk.row(tri(0)) + disk.row(tri(1)) + disk.row(tri(2))).transpose() / 3.0;
      }
      for (int s = 0; s < 2; ++s)
      {
        p.position[s] = mapBack(locators[s], disks[s], p.disk);
      }
      points.push_back(p);
    }
    if (points.size() > maximumGrowth * walkLength)
    {
      break;
    }
  }
  if (!invalid.empty())
  {
    overlayPatchPair(disks, embeddings, locators, walkLength, points, ngonMesh);
    overlaid = true;
    // Crossings rounded next to each other or to a vertex can leave slivers: collapse them.
    const auto foldedCount = [&]() {
      return static_cast<size_t>(std::count_if(ngonMesh.triangles.begin(),
        ngonMesh.triangles.end(), [&](const Eigen::Vector3i& t) { return !ngonMesh.valid(t); }));
    };
    std::vector<char> spare(points.size(), 1);
    std::fill(spare.begin(), spare.begin() + static_cast<std::ptrdiff_t>(walkLength), 0);
    std::vector<char> settled(points.size(), 0);
    std::vector<int> patchOf(ngonMesh.triangles.size(), 0), survivors;
    const double anyLength = std::numeric_limits<double>::infinity();
    for (int pass = 0; pass < maximumCollapsePasses && foldedCount() > 0 &&
         collapsePass(ngonMesh, patchOf, spare, settled, anyLength, survivors) > 0;
         ++pass)
    {
      std::vector<NgonPoint> kept;
      for (const int v : survivors)
      {
        kept.push_back(points[v]);
      }
      points.swap(kept);
    }
    const size_t folded = foldedCount();
    if (folded > 0)
    {
      return failureOf("could not make valid isomorphic meshes: ", folded,
        " triangles of the overlay of a patch pair are degenerate");
    }
  }

  // Final ids: the walk keeps the shapes' boundary and cut ids, interior points get new ones.
  std::vector<int> finalId(points.size());
  for (size_t k = 0; k < points.size(); ++k)
  {
    finalId[k] = points[k].finalId;
    if (finalId[k] < 0)
    {
      finalId[k] = static_cast<int>(positions[0].size());
      positions[0].push_back(points[k].position[0]);
      positions[1].push_back(points[k].position[1]);
    }
  }
  for (const Eigen::Vector3i& t : ngonMesh.triangles)
  {
    triangles.emplace_back(finalId[t(0)], finalId[t(1)], finalId[t(2)]);
  }
  return Status::success();
}

/// The interior lattice points of both shapes (latticePoints) at spacingScale times the
/// automatic (or requested) interior spacing.
InteriorLattices interiorLattices(const Shape (&shapes)[2], double spacing, double spacingScale,
  HelperThread* helper)
{
  InteriorLattices lattice;
  forBothShapes(helper, [&](int s) {
    lattice[s] = latticePoints(shapes[s], spacingScale * interiorSpacing(shapes[s], spacing));
  });
  return lattice;
}

/// Meshes two normalized shapes, given by their corresponding boundaries and their interior
/// lattice points made at spacingScale times the interior spacing (interiorLattices);
/// patchDone(k, count) after each of the count patch pairs, false to abort. With
/// oneSidedChords, chords may cross bottlenecks of one shape only (chooseChord), and the
/// meshing fails with noOneSidedChord when none does (it would mesh as without). Meshes over
/// the point budget after the collapses that keepable(points) says the caller cannot keep are
/// returned valid but not optimized: over the budget the optimization keeps the point count,
/// and would be wasted on them.
Status meshCorresponding(const BoundaryCorrespondence& correspondence,
  const IsomorphicMeshOptions& options, double spacingScale, InteriorLattices lattice,
  Eigen::Index pointBudget, bool oneSidedChords, const std::function<bool(Eigen::Index)>& keepable,
  IsomorphicMeshes& meshes, const std::function<bool(int, int)>& patchDone, HelperThread* helper)
{
  // Boundary vertices: the corresponding loops one after the other, the same ids in both.
  ShapeMesh initial[2];
  std::vector<int> anchorIds;
  for (int s = 0; s < 2; ++s)
  {
    ShapeMesh& mesh = initial[s];
    mesh.loopStart.push_back(0);
    for (const LoopPair& pair : correspondence.loops)
    {
      const Points& loop = s == 0 ? pair.source : pair.target;
      const Eigen::Index row = mesh.vertices.rows();
      mesh.vertices.conservativeResize(row + loop.rows(), 2);
      mesh.vertices.bottomRows(loop.rows()) = loop;
      mesh.loopStart.push_back(static_cast<int>(mesh.vertices.rows()));
      if (s == 0)
      {
        anchorIds.insert(anchorIds.end(), pair.anchors.begin(), pair.anchors.end());
      }
    }
    mesh.boundaryCount = static_cast<int>(mesh.vertices.rows());
    for (size_t l = 0; l + 1 < mesh.loopStart.size(); ++l)
    {
      const int first = mesh.loopStart[l], end = mesh.loopStart[l + 1];
      // An inner anchor (a loop of one point) has no edges.
      for (int v = first; end - first > 1 && v < end; ++v)
      {
        mesh.constraints.emplace_back(v, v + 1 < end ? v + 1 : first);
      }
    }
  }
  const int boundaryCount = initial[0].boundaryCount;
  // Inner anchors, one-point loops, come last: the first one's id ends the loops' points.
  int firstAnchor = boundaryCount;
  for (size_t loop = 0; loop < correspondence.loops.size(); ++loop)
  {
    if (correspondence.loops[loop].source.rows() == 1)
    {
      firstAnchor = std::min(firstAnchor, initial[0].loopStart[loop]);
    }
  }

  // A first triangulation of each shape, with its lattice points, to trace cuts in.
  std::vector<std::vector<int>> neighbours[2];
  const auto triangulateInitial = [&]() {
    forBothShapes(helper, [&](int s) {
      ShapeMesh& mesh = initial[s];
      mesh.vertices.conservativeResize(
        boundaryCount + static_cast<Eigen::Index>(lattice[s].size()), 2);
      for (size_t k = 0; k < lattice[s].size(); ++k)
      {
        mesh.vertices.row(boundaryCount + static_cast<Eigen::Index>(k)) = lattice[s][k].transpose();
      }
      mesh.triangles = constrainedDelaunay(mesh.vertices, mesh.constraints);
      neighbours[s] = adjacency(mesh.vertices.rows(), mesh.triangles);
    });
  };

  // Cuts: each hole joined to the outer loop by corresponding interior paths.
  std::vector<Cut> cuts;
  std::vector<Eigen::Vector2d> cutPoints[2];
  std::vector<char> blocked[2];
  // A cut's points: both paths merged by arc length; their vertices blocked for later cuts.
  auto addCut = [&](Cut cut, const Points (&paths)[2], const std::vector<int> (&pathIds)[2]) {
    LoopPair merged;
    appendMergedPolyline(paths[0], paths[1], merged);
    cut.first = boundaryCount + static_cast<int>(cutPoints[0].size());
    cut.count = static_cast<int>(merged.source.rows());
    for (Eigen::Index k = 0; k < merged.source.rows(); ++k)
    {
      cutPoints[0].push_back(merged.source.row(k).transpose());
      cutPoints[1].push_back(merged.target.row(k).transpose());
    }
    for (int s = 0; s < 2; ++s)
    {
      for (const int v : pathIds[s])
      {
        blocked[s][v] = 1;
      }
    }
    cuts.push_back(cut);
  };
  const auto clearCuts = [&]() {
    cuts.clear();
    for (int s = 0; s < 2; ++s)
    {
      cutPoints[s].clear();
      blocked[s].assign(static_cast<size_t>(initial[s].vertices.rows()), 0);
    }
  };
  constexpr int candidateCount = 16;
  // The points from .. to - 1 (modulo size) of the loop at begin: up to candidateCount of them,
  // evenly spread, or all when all is set (a cut's Dijkstra runs from each candidate).
  const auto loopCandidates = [&](int begin, int size, int from, int to, bool all) {
    std::vector<int> candidates;
    const int span = std::max(1, to - from);
    const int count = all ? span : std::min(span, candidateCount);
    for (int k = 0; k < count; ++k)
    {
      candidates.push_back(begin + (from + (k * span) / count) % size);
    }
    return candidates;
  };
  // Two cuts per hole, from about opposite points of it, so that every patch is a disk; two per
  // inner anchor, which makes it a point of a chord. The loops are cut in the given order.
  const auto cutHoles = [&](const std::vector<size_t>& order) -> Status {
    clearCuts();
    constexpr int cutsPerHole = 2;
    // Holes are cut to the outer loop or to holes cut before them (each patch stays a disk);
    // inner anchors to any loop (not to each other).
    std::vector<char> holeEnds(static_cast<size_t>(boundaryCount), 0), anchorEnds = holeEnds;
    std::fill(holeEnds.begin(), holeEnds.begin() + initial[0].loopStart[1], 1);
    std::fill(anchorEnds.begin(), anchorEnds.begin() + firstAnchor, 1);
    for (const size_t hole : order)
    {
      const int begin = initial[0].loopStart[hole];
      const int size = initial[0].loopStart[hole + 1] - begin;
      int firstHolePoint = -1, firstEnd = -1;
      for (int c = 0; c < cutsPerHole; ++c)
      {
        // The first cut may start anywhere on the hole, the second in the third of the hole
        // opposite the first.
        const int from = c == 0 ? 0 : firstHolePoint - begin + size / 3;
        const int to = c == 0 ? size : firstHolePoint - begin + (2 * size) / 3 + 1;
        const std::vector<int> candidates = loopCandidates(begin, size, from, to, false);
        const ShapeMesh* pair[2] = { &initial[0], &initial[1] };
        const std::vector<char>* block[2] = { &blocked[0], &blocked[1] };
        Points paths[2];
        std::vector<int> pathIds[2];
        Cut cut;
        std::vector<int> everyPoint(static_cast<size_t>(size));
        std::iota(everyPoint.begin(), everyPoint.end(), begin);
        // An inner anchor's second cut ends on another loop than its first where it can, else
        // on the far side of the same loop: two cuts to nearby points would bound a sliver
        // patch, long where the shapes' boundaries correspond far from the anchor.
        std::vector<std::vector<char>> endChoices = { size == 1 ? anchorEnds : holeEnds };
        if (size == 1 && c == 1)
        {
          const int loop = static_cast<int>(
            std::upper_bound(initial[0].loopStart.begin(), initial[0].loopStart.end(), firstEnd) -
            initial[0].loopStart.begin()) - 1;
          const int loopBegin = initial[0].loopStart[loop];
          const int loopSize = initial[0].loopStart[loop + 1] - loopBegin;
          std::vector<char> otherLoops = anchorEnds, farSide = anchorEnds;
          for (int k = 0; k < loopSize; ++k)
          {
            otherLoops[loopBegin + k] = 0;
            const int apart = std::abs(k - (firstEnd - loopBegin));
            farSide[loopBegin + k] = std::min(apart, loopSize - apart) >= loopSize / 4 ? 1 : 0;
          }
          endChoices.insert(endChoices.begin(), { otherLoops, farSide });
        }
        bool found = false;
        for (size_t e = 0; e < endChoices.size() && !found; ++e)
        {
          found = chooseCut(pair, block, candidates, endChoices[e], neighbours, paths, cut.outer,
                    cut.hole, pathIds, helper) ||
            chooseCut(pair, block, everyPoint, endChoices[e], neighbours, paths, cut.outer,
              cut.hole, pathIds, helper);
        }
        if (!found)
        {
          return failureOf("no cut joins hole ", hole,
            " to the outer boundary or an earlier hole in both shapes");
        }
        firstHolePoint = c == 0 ? cut.hole : firstHolePoint;
        firstEnd = c == 0 ? cut.outer : firstEnd;
        addCut(cut, paths, pathIds);
        if (size == 1)
        {
          // An inner anchor: the second cut leaves from it too, making it a point of a chord.
          blocked[0][begin] = blocked[1][begin] = 0;
        }
      }
      if (size > 1)
      {
        std::fill(holeEnds.begin() + begin, holeEnds.begin() + begin + size, 1);
      }
    }
    return Status::success();
  };
  // The fallback when no order of those cuts works: one chain of cuts from the outer loop
  // through every hole and inner anchor, each next the nearest one to the loop before (in both
  // shapes), and back to the outer loop; it leaves a hole from the third opposite where it came
  // in, and the outer loop a quarter of it or more from where it started. Nothing lies beside
  // the chain for the shapes to disagree about (it is one path from the outer loop to itself),
  // so it is found wherever paths are; its two sides are the patches, before the chords.
  const auto cutChain = [&](std::vector<size_t> loops) -> Status {
    clearCuts();
    const std::vector<int>& loopStart = initial[0].loopStart;
    const double diagonals[2] = { boundingBoxDiagonal(initial[0].vertices),
      boundingBoxDiagonal(initial[1].vertices) };
    const auto loopDistance = [&](size_t a, size_t b) {
      double total = 0.0;
      for (int s = 0; s < 2; ++s)
      {
        const Points& V = initial[s].vertices;
        double nearest = std::numeric_limits<double>::infinity();
        for (int i = loopStart[a]; i < loopStart[a + 1]; ++i)
        {
          for (int j = loopStart[b]; j < loopStart[b + 1]; ++j)
          {
            nearest = std::min(nearest, (V.row(i) - V.row(j)).squaredNorm());
          }
        }
        total += std::sqrt(nearest) / diagonals[s];
      }
      return total;
    };
    if (loops.empty())
    {
      return Status::success();
    }
    // The points the next link may end at, on loop previous; the chain's start on the outer loop.
    std::vector<char> ends(static_cast<size_t>(boundaryCount), 0);
    std::fill(ends.begin(), ends.begin() + loopStart[1], 1);
    size_t previous = 0;
    int start = -1;
    for (;;)
    {
      const bool back = loops.empty();
      std::vector<int> sources[2];
      std::vector<std::vector<char>> endChoices = { ends };
      if (back)
      {
        for (int v = 0; v < boundaryCount; ++v)
        {
          if (ends[v])
          {
            sources[0].push_back(v);
          }
        }
        const int outerSize = loopStart[1];
        std::vector<char> outer(static_cast<size_t>(boundaryCount), 0), farSide = outer;
        for (int v = 0; v < outerSize; ++v)
        {
          const int apart = std::abs(v - start);
          outer[v] = 1;
          farSide[v] = std::min(apart, outerSize - apart) >= outerSize / 4 ? 1 : 0;
        }
        endChoices = { farSide, outer };
      }
      else
      {
        // The nearest loop, each distance computed once.
        size_t nearest = 0;
        double nearestDistance = std::numeric_limits<double>::infinity();
        for (size_t l = 0; l < loops.size(); ++l)
        {
          const double distance = loopDistance(previous, loops[l]);
          if (distance < nearestDistance)
          {
            nearest = l;
            nearestDistance = distance;
          }
        }
        previous = loops[nearest];
        loops.erase(loops.begin() + static_cast<std::ptrdiff_t>(nearest));
        const int begin = loopStart[previous], size = loopStart[previous + 1] - begin;
        sources[0] = loopCandidates(begin, size, 0, size, false);
        sources[1] = loopCandidates(begin, size, 0, size, true);
      }
      const ShapeMesh* pair[2] = { &initial[0], &initial[1] };
      const std::vector<char>* block[2] = { &blocked[0], &blocked[1] };
      Points paths[2];
      std::vector<int> pathIds[2];
      Cut cut;
      bool found = false;
      for (size_t e = 0; e < endChoices.size() && !found; ++e)
      {
        found = chooseCut(pair, block, sources[0], endChoices[e], neighbours, paths, cut.outer,
                  cut.hole, pathIds, helper) ||
          chooseCut(pair, block, sources[1], endChoices[e], neighbours, paths, cut.outer, cut.hole,
            pathIds, helper);
      }
      if (!found)
      {
        return failureOf("no chain of cuts joins the holes and inner anchors to the outer "
                         "boundary in both shapes");
      }
      addCut(cut, paths, pathIds);
      start = start < 0 ? cut.outer : start;
      if (back)
      {
        break;
      }
      // The next link leaves this loop: an inner anchor from itself, a hole opposite.
      const int begin = loopStart[previous], size = loopStart[previous + 1] - begin;
      std::fill(ends.begin(), ends.end(), 0);
      for (const int v : loopCandidates(
             begin, size, cut.hole - begin + size / 3, cut.hole - begin + (2 * size) / 3 + 1, true))
      {
        ends[v] = 1;
      }
      blocked[0][cut.hole] = blocked[1][cut.hole] = size > 1 ? 1 : 0;
    }
    return Status::success();
  };
  // Where the lattice is too sparse for paths (strokes thinner than its spacing), the
  // triangles' centroids are added, in both shapes, until the cuts are found.
  // A hole (or an inner anchor) must lie on the same side of the earlier cuts in both shapes:
  // when one order of cutting leaves it no common path, the others are tried (holes or anchors
  // first; the holes in each cyclic rotation of their order, forwards and backwards).
  std::vector<size_t> holes, anchors;
  for (size_t loop = 1; loop < correspondence.loops.size(); ++loop)
  {
    (correspondence.loops[loop].source.rows() > 1 ? holes : anchors).push_back(loop);
  }
  std::vector<std::vector<size_t>> orders;
  for (int direction = 0; direction < 2; ++direction)
  {
    for (size_t rotation = 0; rotation < std::max<size_t>(1, holes.size()); ++rotation)
    {
      std::vector<size_t> holeOrder = holes;
      std::rotate(holeOrder.begin(), holeOrder.begin() + static_cast<std::ptrdiff_t>(rotation),
        holeOrder.end());
      if (direction == 1)
      {
        std::reverse(holeOrder.begin(), holeOrder.end());
      }
      for (const bool holesFirst : { true, false })
      {
        std::vector<size_t> order = holesFirst ? holeOrder : anchors;
        const std::vector<size_t>& rest = holesFirst ? anchors : holeOrder;
        order.insert(order.end(), rest.begin(), rest.end());
        if (std::find(orders.begin(), orders.end(), order) == orders.end())
        {
          orders.push_back(order);
        }
      }
    }
  }
  constexpr int maximumDensifications = 3;
  triangulateInitial();
  for (int round = 0;; ++round)
  {
    Status status = Status::failure("no cutting order tried");
    for (size_t o = 0; o < orders.size() && !status.ok; ++o)
    {
      status = cutHoles(orders[o]);
    }
    if (!status.ok)
    {
      std::vector<size_t> loops = holes;
      loops.insert(loops.end(), anchors.begin(), anchors.end());
      status = cutChain(loops);
    }
    if (status.ok)
    {
      break;
    }
    if (round == maximumDensifications)
    {
      return status;
    }
    for (int s = 0; s < 2; ++s)
    {
      const Triangles& T = initial[s].triangles;
      for (Eigen::Index t = 0; t < T.rows(); ++t)
      {
        lattice[s].push_back((initial[s].vertices.row(T(t, 0)) + initial[s].vertices.row(T(t, 1)) +
                               initial[s].vertices.row(T(t, 2)))
                               .transpose() /
          3.0);
      }
    }
    triangulateInitial();
  }
  // Chords across bottlenecks of the outer boundary, so that concave shapes are dissected
  // into less concave patches.
  bool anyOneSided = false;
  for (int chord = 0; chord < maximumChords; ++chord)
  {
    const ShapeMesh* pair[2] = { &initial[0], &initial[1] };
    const std::vector<char>* block[2] = { &blocked[0], &blocked[1] };
    Points paths[2];
    std::vector<int> pathIds[2];
    Cut cut;
    bool oneSided = false;
    if (!chooseChord(pair, block, neighbours, bottleneckRatio,
          oneSidedChords ? oneSidedBottleneckRatio : 0.0, paths, cut.outer, cut.hole, pathIds,
          oneSided, helper))
    {
      break;
    }
    anyOneSided = anyOneSided || oneSided;
    addCut(cut, paths, pathIds);
  }
  if (oneSidedChords && !anyOneSided)
  {
    return Status::failure(noOneSidedChord);
  }
  const int cutCount = static_cast<int>(cutPoints[0].size());
  const int fixedCount = boundaryCount + cutCount;

  // Final triangulation of each shape: boundary, cut points, the lattice points not on a cut;
  // then its patches: the pieces the loops and cuts bound.
  ShapeMesh meshesOf[2];
  std::map<std::vector<int>, int> patchKeys[2];
  std::vector<Disk> patchDisks[2];
  forBothShapes(helper, [&](int s) {
    ShapeMesh& mesh = meshesOf[s];
    mesh.loopStart = initial[s].loopStart;
    mesh.boundaryCount = boundaryCount;
    mesh.constraints = initial[s].constraints;
    std::vector<Eigen::Vector2d> points;
    for (int v = 0; v < boundaryCount; ++v)
    {
      points.push_back(initial[s].vertices.row(v).transpose());
    }
    points.insert(points.end(), cutPoints[s].begin(), cutPoints[s].end());
    for (size_t k = 0; k < lattice[s].size(); ++k)
    {
      if (!blocked[s][boundaryCount + k])
      {
        points.push_back(lattice[s][k]);
      }
    }
    mesh.vertices.resize(static_cast<Eigen::Index>(points.size()), 2);
    for (size_t k = 0; k < points.size(); ++k)
    {
      mesh.vertices.row(static_cast<Eigen::Index>(k)) = points[k].transpose();
    }
    for (const Cut& cut : cuts)
    {
      int previous = cut.outer;
      for (int k = 0; k < cut.count; ++k)
      {
        mesh.constraints.emplace_back(previous, cut.first + k);
        previous = cut.first + k;
      }
      mesh.constraints.emplace_back(previous, cut.hole);
    }
    // The loops bound the shape; cuts are edges inside it. Without cuts, the points and
    // constraints are the initial ones, and so is their triangulation.
    const bool uncut = mesh.constraints.size() == initial[s].constraints.size() &&
      mesh.vertices.rows() == initial[s].vertices.rows() && mesh.vertices == initial[s].vertices;
    mesh.triangles = uncut
      ? initial[s].triangles
      : constrainedDelaunay(mesh.vertices, mesh.constraints, initial[s].constraints.size());
    patchDisks[s] = splitIntoPatches(mesh);
  });
  for (int s = 0; s < 2; ++s)
  {
    for (size_t p = 0; p < patchDisks[s].size(); ++p)
    {
      if (patchDisks[s][p].walk.empty())
      {
        return failureOf("internal error: a patch of the ", s == 0 ? "source" : "target",
          " shape is not a disk");
      }
      std::vector<int> key;
      for (const int v : patchDisks[s][p].walk)
      {
        key.push_back(patchDisks[s][p].original[v]);
      }
      patchKeys[s][key] = static_cast<int>(p);
    }
  }
  if (patchKeys[0].size() != patchKeys[1].size())
  {
    return failureOf("internal error: the cuts split the shapes into ", patchKeys[0].size(),
      " and ", patchKeys[1].size(), " patches");
  }

  // Each pair of corresponding patches meshed alike in its n-gon.
  const double areaScale[2] = { 1e-12 * std::pow(boundingBoxDiagonal(initial[0].vertices), 2),
    1e-12 * std::pow(boundingBoxDiagonal(initial[1].vertices), 2) };
  MeshPair result;
  result.sourceArea = areaScale[0];
  result.targetArea = areaScale[1];
  std::vector<Eigen::Vector2d> positions[2];
  for (int s = 0; s < 2; ++s)
  {
    for (int v = 0; v < fixedCount; ++v)
    {
      positions[s].push_back(meshesOf[s].vertices.row(v).transpose());
    }
  }
  std::vector<int> patchIds;
  // The interior vertices of overlaid patch pairs (collapsible before optimization).
  std::vector<char> spare(static_cast<size_t>(fixedCount), 0);
  int patch = 0;
  for (const auto& [key, sourcePatch] : patchKeys[0])
  {
    const auto match = patchKeys[1].find(key);
    if (match == patchKeys[1].end())
    {
      return failureOf("internal error: a source patch has no counterpart in the target");
    }
    const Disk disks[2] = { patchDisks[0][sourcePatch], patchDisks[1][match->second] };
    bool overlaid = false;
    const Status status =
      meshPatchPair(disks, options, areaScale, positions, result.triangles, overlaid, helper);
    spare.resize(positions[0].size(), overlaid ? 1 : 0);
    if (!status.ok)
    {
      return status;
    }
    patchIds.resize(result.triangles.size(), patch++);
    if (!patchDone(patch, static_cast<int>(patchKeys[0].size())))
    {
      return Status::failure(meshingAborted);
    }
  }
  // Slits close: their open loops were meshed around as holes; every triangle must stay valid.
  for (const SlitPairing& pairing : correspondence.slits)
  {
    const int s = pairing.shape;
    const int first = initial[s].loopStart[pairing.loop];
    for (Eigen::Index i = 0; i < pairing.slit.closed.rows(); ++i)
    {
      positions[s][first + i] = pairing.slit.closed.row(i).transpose();
    }
  }
  const int next = static_cast<int>(positions[0].size());
  result.source.resize(next, 2);
  result.target.resize(next, 2);
  for (int v = 0; v < next; ++v)
  {
    result.source.row(v) = positions[0][v].transpose();
    result.target.row(v) = positions[1][v].transpose();
  }

  // Optimization flips no cut edge, so that every triangle stays in its patch.
  std::set<EdgeKey> patchBorders;
  for (const Cut& cut : cuts)
  {
    int previous = cut.outer;
    for (int k = 0; k < cut.count; ++k)
    {
      patchBorders.insert(edgeKey(previous, cut.first + k));
      previous = cut.first + k;
    }
    patchBorders.insert(edgeKey(previous, cut.hole));
  }
  // A triangle beside a slit can fold as it closes (one with an edge along the slit and its
  // third point ahead of the tip, on the slit's line): edge flips and a smoothing pass that
  // moves a vertex wherever that makes its star valid repair it, else this placement fails.
  const auto allValid = [&]() {
    return std::all_of(result.triangles.begin(), result.triangles.end(),
      [&](const Eigen::Vector3i& t) { return result.valid(t); });
  };
  // Boundary vertices stay where they are; interior and cut vertices move.
  const auto pinnedBoundary = [&]() {
    std::vector<char> pinned(static_cast<size_t>(result.source.rows()), 0);
    std::fill(pinned.begin(), pinned.begin() + boundaryCount, 1);
    return pinned;
  };
  if (!correspondence.slits.empty() && !allValid())
  {
    flipPass(result, patchBorders, false);
    const std::vector<char> pinned = pinnedBoundary();
    smooth(result.source, areaScale[0], result.triangles, pinned, true);
    smooth(result.target, areaScale[1], result.triangles, pinned, true);
    flipPass(result, patchBorders, false);
    if (!allValid())
    {
      return failureOf("a triangle beside a slit folds when the slit closes");
    }
  }
  if (options.optimize)
  {
    // Overlays leave points to spare: collapse them where that does not lower the angles (at a
    // requested density, only edges well below the requested length).
    const double collapsible = options.targetEdgeLength > 0.0
      ? 0.5 * spacingScale * options.targetEdgeLength
      : std::numeric_limits<double>::infinity();
    std::vector<int> survivors;
    std::vector<char> settled(spare.size(), 0);
    const auto collapseSpare = [&]() {
      for (int pass = 0; pass < maximumCollapsePasses &&
           collapsePass(result, patchIds, spare, settled, collapsible, survivors) > 0;
           ++pass)
      {
      }
    };
    collapseSpare();
    // Still over the budget: any interior point may go on the same terms.
    if (result.source.rows() > pointBudget)
    {
      std::fill(spare.begin() + fixedCount, spare.end(), 1);
      collapseSpare();
    }
  }
  if (options.optimize && (result.source.rows() <= pointBudget || keepable(result.source.rows())))
  {
    std::vector<char> pinned = pinnedBoundary();
    // The points a shape's boundary got from the other shape may slide along it (its input
    // points may not; nor may the points of a slit, whose two sides must stay together).
    std::vector<char> slidable[2];
    for (int s = 0; s < 2; ++s)
    {
      slidable[s].assign(static_cast<size_t>(boundaryCount), 0);
      for (size_t l = 0; l < correspondence.loops.size(); ++l)
      {
        const LoopPair& pair = correspondence.loops[l];
        const bool slit = std::any_of(correspondence.slits.begin(), correspondence.slits.end(),
          [&](const SlitPairing& p) { return p.loop == l && p.shape == s; });
        const std::vector<bool>& input = s == 0 ? pair.sourceInput : pair.targetInput;
        for (size_t k = 0; !slit && pair.source.rows() > 1 && k < input.size(); ++k)
        {
          slidable[s][initial[0].loopStart[l] + k] = input[k] ? 0 : 1;
        }
      }
    }
    // passes passes of flips and vertex moves; with finish, a last flip pass.
    const auto optimizePasses = [&](MeshPair& mesh, int passes, bool finish) {
      optimizeMeshPair(mesh, patchBorders, pinned, slidable, passes, finish);
    };
    const auto optimizeTogether = [&]() { optimizePasses(result, optimizationPasses, true); };
    const auto smallestAngle = [](const MeshPair& mesh) {
      double smallest = 1.0;
      for (const Eigen::Vector3i& t : mesh.triangles)
      {
        smallest = std::min(smallest, mesh.quality(t));
      }
      return smallest;
    };
    // The first optimization pass is made twice: once with the target relaxed against the
    // source first, the map between the meshes as close to a similarity as the boundaries let it
    // be (MapRelaxation.h), so that a triangle shaped well in one mesh is shaped well in the
    // other; once without. The relaxation copies the source's slivers into the target too, so
    // the larger smallest angle after that pass decides which goes on (flips keep each
    // triangle's index and patch). The two trials are independent.
    MeshPair relaxed = result;
    inParallel(
      helper,
      [&]() {
        relaxMap(relaxed.source, relaxed.target, relaxed.triangles, pinned,
          slideDirections(relaxed.target, relaxed.triangles, slidable[1]), areaScale[1],
          mapRelaxationSteps);
        optimizePasses(relaxed, 1, false);
      },
      [&]() { optimizePasses(result, 1, false); });
    if (smallestAngle(relaxed) >= smallestAngle(result))
    {
      result = std::move(relaxed);
    }
    optimizePasses(result, optimizationPasses - 1, true);
    // Triangles still sharper than the target angle in either mesh get their longest edge
    // split (there), in both meshes alike, then a flip and a smoothing pass; the points may
    // grow by half at most, and at the automatic density not beyond the point budget.
    // Kept only when the smallest angle improves.
    const double before = smallestAngle(result);
    const MeshPair unrefined = result;
    const std::vector<int> unrefinedPatchIds = patchIds;
    const std::set<EdgeKey> unrefinedBorders = patchBorders;
    const Eigen::Index limit = std::min<Eigen::Index>(3 * result.source.rows() / 2, pointBudget);
    int splits = 0;
    for (int round = 0; round < maximumAngleRounds && result.source.rows() < limit; ++round)
    {
      const int split = splitSharpTriangles(result, patchIds, patchBorders, pinned,
        targetMinimumAngleSine, limit - result.source.rows());
      if (split == 0)
      {
        break;
      }
      splits += split;
      flipPass(result, patchBorders, true, 1);
      smooth(result.source, areaScale[0], result.triangles, pinned);
      smooth(result.target, areaScale[1], result.triangles, pinned);
    }
    if (splits > 0)
    {
      optimizeTogether();
      if (smallestAngle(result) <= before)
      {
        result = unrefined;
        patchIds = unrefinedPatchIds;
        patchBorders = unrefinedBorders;
      }
    }
  }

  meshes = IsomorphicMeshes{};
  meshes.source = result.source;
  meshes.target = result.target;
  meshes.triangles.resize(static_cast<Eigen::Index>(result.triangles.size()), 3);
  for (size_t t = 0; t < result.triangles.size(); ++t)
  {
    meshes.triangles.row(static_cast<Eigen::Index>(t)) = result.triangles[t].transpose();
  }
  meshes.anchorIds.assign(static_cast<size_t>(result.source.rows()), -1);
  std::copy(anchorIds.begin(), anchorIds.end(), meshes.anchorIds.begin());
  meshes.patches = patch;
  meshes.patchIds = patchIds;
  for (const LoopPair& pair : correspondence.loops)
  {
    meshes.sourceBoundaryPoints +=
      static_cast<int>(std::count(pair.sourceInput.begin(), pair.sourceInput.end(), true));
    meshes.targetBoundaryPoints +=
      static_cast<int>(std::count(pair.targetInput.begin(), pair.targetInput.end(), true));
  }
  meshes.sourceMinimumAngle = minimumAngle(meshes.source, meshes.triangles);
  meshes.targetMinimumAngle = minimumAngle(meshes.target, meshes.triangles);
  return Status::success();
}

/// Whether two correspondences give the meshing the same input: the same loop pairs (points,
/// anchors, which points are input ones) and the same slits.
bool sameMeshingInput(const BoundaryCorrespondence& a, const BoundaryCorrespondence& b)
{
  const auto samePoints = [](const Points& p, const Points& q) {
    return p.rows() == q.rows() && p == q;
  };
  const auto sameLoops = [&](const LoopPair& p, const LoopPair& q) {
    return samePoints(p.source, q.source) && samePoints(p.target, q.target) &&
      p.anchors == q.anchors && p.sourceInput == q.sourceInput && p.targetInput == q.targetInput;
  };
  const auto sameSlits = [&](const SlitPairing& p, const SlitPairing& q) {
    return p.loop == q.loop && p.shape == q.shape && samePoints(p.slit.closed, q.slit.closed) &&
      samePoints(p.slit.open, q.slit.open);
  };
  return std::equal(a.loops.begin(), a.loops.end(), b.loops.begin(), b.loops.end(), sameLoops) &&
    std::equal(a.slits.begin(), a.slits.end(), b.slits.begin(), b.slits.end(), sameSlits);
}

/// How unevenly the meshes' triangles change area between source and target: the root mean
/// square, weighted by source area, of log((target area share) / (source area share)); 0 when
/// every triangle keeps its share.
double areaDistortion(const IsomorphicMeshes& meshes)
{
  const Triangles& T = meshes.triangles;
  Eigen::VectorXd source(T.rows()), target(T.rows());
  for (Eigen::Index t = 0; t < T.rows(); ++t)
  {
    source(t) = triangleArea(meshes.source, T(t, 0), T(t, 1), T(t, 2));
    target(t) = triangleArea(meshes.target, T(t, 0), T(t, 1), T(t, 2));
  }
  const double sourceTotal = source.sum(), targetTotal = target.sum();
  double sum = 0.0;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
  {
    const double logRatio = std::log((target(t) / targetTotal) / (source(t) / sourceTotal));
    sum += source(t) / sourceTotal * logRatio * logRatio;
  }
  return std::sqrt(sum);
}

/// Mean edge length of the triangles T at positions V (each edge counted once per triangle).
double meanEdgeLength(const Points& V, const Triangles& T)
{
  double total = 0.0;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      total += (V.row(T(t, k)) - V.row(T(t, (k + 1) % 3))).norm();
    }
  }
  return T.rows() > 0 ? total / (3.0 * static_cast<double>(T.rows())) : 0.0;
}

/// Splits every triangle into four at its edge midpoints, in both meshes alike: they stay
/// isomorphic and valid, every angle is kept, and boundary midpoints lie on the boundary edges.
void subdivide(IsomorphicMeshes& meshes)
{
  std::map<EdgeKey, int> midpoints;
  std::vector<Eigen::Vector2d> added[2];
  const int vertexCount = static_cast<int>(meshes.source.rows());
  const auto midpoint = [&](int a, int b) {
    const auto [slot, isNew] =
      midpoints.emplace(edgeKey(a, b), vertexCount + static_cast<int>(added[0].size()));
    if (isNew)
    {
      added[0].push_back(0.5 * (meshes.source.row(a) + meshes.source.row(b)).transpose());
      added[1].push_back(0.5 * (meshes.target.row(a) + meshes.target.row(b)).transpose());
    }
    return slot->second;
  };
  Triangles refined(4 * meshes.triangles.rows(), 3);
  std::vector<int> patchIds;
  patchIds.reserve(static_cast<size_t>(refined.rows()));
  for (Eigen::Index t = 0; t < meshes.triangles.rows(); ++t)
  {
    const int a = meshes.triangles(t, 0), b = meshes.triangles(t, 1), c = meshes.triangles(t, 2);
    const int ab = midpoint(a, b), bc = midpoint(b, c), ca = midpoint(c, a);
    refined.row(4 * t) << a, ab, ca;
    refined.row(4 * t + 1) << ab, b, bc;
    refined.row(4 * t + 2) << ca, bc, c;
    refined.row(4 * t + 3) << ab, bc, ca;
    patchIds.insert(patchIds.end(), 4, meshes.patchIds[static_cast<size_t>(t)]);
  }
  for (int s = 0; s < 2; ++s)
  {
    Points& V = s == 0 ? meshes.source : meshes.target;
    V.conservativeResize(vertexCount + static_cast<Eigen::Index>(added[s].size()), 2);
    for (size_t k = 0; k < added[s].size(); ++k)
    {
      V.row(vertexCount + static_cast<Eigen::Index>(k)) = added[s][k].transpose();
    }
  }
  meshes.triangles = std::move(refined);
  meshes.patchIds = std::move(patchIds);
  meshes.anchorIds.resize(static_cast<size_t>(meshes.source.rows()), -1);
}

/// Finished meshes as a mesh pair to refine or optimize; pinned (#V flags) gets the boundary
/// vertices and the anchors, borders the edges between patches (not to be flipped).
MeshPair finishedPair(const IsomorphicMeshes& meshes, std::vector<char>& pinned, std::set<EdgeKey>& borders)
{
  MeshPair pair;
  pair.source = meshes.source;
  pair.target = meshes.target;
  pair.sourceArea = 1e-12 * std::pow(boundingBoxDiagonal(pair.source), 2);
  pair.targetArea = 1e-12 * std::pow(boundingBoxDiagonal(pair.target), 2);
  for (Eigen::Index t = 0; t < meshes.triangles.rows(); ++t)
  {
    pair.triangles.push_back(meshes.triangles.row(t).transpose());
  }
  pinned.assign(static_cast<size_t>(pair.source.rows()), 0);
  borders.clear();
  EdgeIndex(pair.triangles).forEachEdge([&](const EdgeKey& edge, const EdgeIndex::Entry* first,
                                          const EdgeIndex::Entry* last) {
    if (last - first == 1)
    {
      pinned[static_cast<size_t>(edge.first)] = pinned[static_cast<size_t>(edge.second)] = 1;
    }
    else if (meshes.patchIds[static_cast<size_t>(first[0].second)] !=
      meshes.patchIds[static_cast<size_t>(first[1].second)])
    {
      borders.insert(edge);
    }
  });
  for (size_t v = 0; v < meshes.anchorIds.size(); ++v)
  {
    pinned[v] = pinned[v] || meshes.anchorIds[v] >= 0;
  }
  return pair;
}

/// A mesh pair's positions and triangles back into meshes.
void storePair(const MeshPair& pair, IsomorphicMeshes& meshes)
{
  meshes.source = pair.source;
  meshes.target = pair.target;
  meshes.triangles.resize(static_cast<Eigen::Index>(pair.triangles.size()), 3);
  for (size_t t = 0; t < pair.triangles.size(); ++t)
  {
    meshes.triangles.row(static_cast<Eigen::Index>(t)) = pair.triangles[t].transpose();
  }
}

/// The optimization's passes (optimizeMeshPair) over finished meshes: boundary vertices and
/// anchors pinned, the edges between patches and along the boundary not flipped. Subdivided
/// meshes keep their coarse parents' shapes; these passes shape the children in each mesh.
void optimizeFinished(IsomorphicMeshes& meshes)
{
  std::vector<char> pinned;
  std::set<EdgeKey> borders;
  MeshPair pair = finishedPair(meshes, pinned, borders);
  const std::vector<char> noneSlide[2];
  optimizeMeshPair(pair, borders, pinned, noneSlide, optimizationPasses, true);
  storePair(pair, meshes);
}

/// At a requested edge length (options.targetEdgeLength > 0): the automatic density's meshes with
/// every triangle split into four (valid by construction, each triangle keeping its shape) until
/// their mean edge is at most sqrt(2) times the length asked, at most maximumSubdivisions times,
/// then optimized again (when options ask and they were split). subdivisions gets the number of
/// splits: 0 when the automatic meshes are already about as fine as asked.
Status subdividedMeshes(const Shape& sourceShape, const Shape& targetShape,
  const IsomorphicMeshOptions& options, IsomorphicMeshes& meshes, int& subdivisions,
  const ProgressCallback& progress)
{
  constexpr int maximumSubdivisions = 6;
  IsomorphicMeshOptions automaticDensity = options;
  automaticDensity.targetEdgeLength = 0.0;
  subdivisions = 0;
  const Status status = buildIsomorphicMeshes(sourceShape, targetShape, automaticDensity, meshes, progress);
  if (!status.ok)
  {
    return status;
  }
  const double spacing = std::max(
    meanEdgeLength(meshes.source, meshes.triangles), meanEdgeLength(meshes.target, meshes.triangles));
  for (; subdivisions < maximumSubdivisions &&
       spacing / std::pow(2.0, subdivisions) > options.targetEdgeLength * std::sqrt(2.0);
       ++subdivisions)
  {
    subdivide(meshes);
  }
  if (options.optimize && subdivisions > 0)
  {
    optimizeFinished(meshes);
  }
  meshes.sourceMinimumAngle = minimumAngle(meshes.source, meshes.triangles);
  meshes.targetMinimumAngle = minimumAngle(meshes.target, meshes.triangles);
  meshes.pointBudget = 0;
  return status;
}

/// Meshes made with the source and target shapes' roles exchanged, turned back.
void exchangeRoles(IsomorphicMeshes& meshes)
{
  std::swap(meshes.source, meshes.target);
  std::swap(meshes.sourceBoundaryPoints, meshes.targetBoundaryPoints);
  std::swap(meshes.sourceMinimumAngle, meshes.targetMinimumAngle);
}

/// A correspondence with the source and target shapes' roles exchanged.
void exchangeRoles(BoundaryCorrespondence& correspondence)
{
  for (LoopPair& pair : correspondence.loops)
  {
    std::swap(pair.source, pair.target);
    std::swap(pair.sourceInput, pair.targetInput);
  }
  for (SlitPairing& slit : correspondence.slits)
  {
    slit.shape = 1 - slit.shape;
  }
}

/// buildIsomorphicMeshes; with exchanging, meshes still over the point budget or sharper than
/// the angle target are made again with the two shapes' roles exchanged (meshShapes without).
/// A helper thread when the options (threads >= 0) allow two or more threads (0: one per core).
std::unique_ptr<HelperThread> helperThreadFor(const IsomorphicMeshOptions& options)
{
  const unsigned threads =
    options.threads == 0 ? std::thread::hardware_concurrency() : static_cast<unsigned>(options.threads);
  return threads >= 2 ? std::make_unique<HelperThread>() : nullptr;
}

/// The smaller of the two meshes' smallest angles, in degrees.
double smallerAngle(const IsomorphicMeshes& meshes)
{
  return std::min(meshes.sourceMinimumAngle, meshes.targetMinimumAngle);
}

/// budgetMet: the caller has meshes within the point budget already, and keeps none over it.
/// polygonSpacing (automatic density only; 0 = none): the boundary edges longer than it are
/// split and the lattice made at it, as at a requested spacing, but within the point budget.
Status meshShapes(const Shape& sourceShape, const Shape& targetShape,
  const IsomorphicMeshOptions& options, IsomorphicMeshes& meshes, const ProgressCallback& callersProgress,
  bool exchanging, bool budgetMet, double polygonSpacing = 0.0)
{
  ProgressCallback progress = callersProgress;
  if (!(options.targetEdgeLength >= 0.0) || !std::isfinite(options.targetEdgeLength))
  {
    return failureOf("the target edge length must be 0 (automatic) or positive, not ",
      options.targetEdgeLength);
  }
  if (!(options.mergeThreshold >= 0.0 && options.mergeThreshold <= 1.0))
  {
    return failureOf("the merge threshold must lie in [0, 1], not ", options.mergeThreshold);
  }
  if (options.threads < 0)
  {
    return failureOf("the number of threads must be 0 (one per core) or positive, not ", options.threads);
  }
  const std::unique_ptr<HelperThread> helper = helperThreadFor(options);
  Shape shapes[2] = { sourceShape, targetShape };
  for (int s = 0; s < 2; ++s)
  {
    const Status status = normalizeShape(shapes[s], s == 0 ? "source" : "target");
    if (!status.ok)
    {
      return status;
    }
  }
  // Slits go near where their holes land, again at the roomiest point and along the spine; the
  // loops are paired by arc length, and again with their corners matched (correspondBoundaries);
  // all of this at the aligned shift of the outer loops, and again at the least distorted one
  // when that is clearly less distorted (and no slit is needed). The best pair of meshes is
  // kept: within the point budget first, then the less distorted; over it, the fewer points
  // (the attempts after the first report no further progress, only check for an abort). Over
  // the budget, the best candidate is meshed again with chords across bottlenecks of one shape.
  const bool automatic = options.targetEdgeLength == 0.0;
  // The interior lattice's spacing and the length boundary edges are split to (0: automatic).
  const double spacing = automatic ? polygonSpacing : options.targetEdgeLength;
  // At a requested edge length, the automatic density's meshes subdivided to it come first.
  // When they had to be split, they are the meshes: meshed directly at the spacing, 14 of the
  // letter pairs at 2-5 % of their height were never clearly less sharp (at most 1.11 times the
  // smaller smallest angle; often clearly sharper, up to 3.4 times) and had 1.1-4.7 times as
  // many points, and at 0.25 % O -> D took 22 s against 0.16 s (94,040 points at 16.4 degrees
  // against 38,400 at 27.4). When they are already about as fine as asked, the direct meshes at
  // the (coarser) spacing are made too, and kept unless clearly sharper.
  IsomorphicMeshes subdivided;
  Status subdividedStatus = Status::failure("no subdivided meshes were made");
  if (!automatic)
  {
    int subdivisions = 0;
    subdividedStatus = subdividedMeshes(sourceShape, targetShape, options, subdivided, subdivisions,
      [&](double fraction) { return !callersProgress || callersProgress(0.5 * fraction); });
    if (subdividedStatus.message == meshingAborted)
    {
      return subdividedStatus;
    }
    if (subdividedStatus.ok && subdivisions > 0)
    {
      meshes = std::move(subdivided);
      return callersProgress && !callersProgress(1.0) ? Status::failure(meshingAborted) : subdividedStatus;
    }
    progress = [&](double fraction) { return !callersProgress || callersProgress(0.5 + 0.5 * fraction); };
  }
  // At the automatic density, coarsen the interior lattice until the meshes have at most twice
  // as many points as the two boundaries together (the paper's economy), keeping the smallest.
  int budget = 0;
  for (const Shape& shape : shapes)
  {
    for (const Points& loop : shape.loops)
    {
      budget += 2 * static_cast<int>(loop.rows());
    }
  }
  const auto withinBudget = [&](const IsomorphicMeshes& m) {
    return !automatic || m.source.rows() <= budget;
  };
  // Of two meshings: the less distorted, unless the other's smallest angle is clearly larger
  // and its distortion not clearly larger.
  const auto betterMeshes = [&](const IsomorphicMeshes& a, const IsomorphicMeshes& b) {
    const double distortion[2] = { areaDistortion(a), areaDistortion(b) };
    const double angle[2] = { smallerAngle(a), smallerAngle(b) };
    if (angle[0] > clearAngleGain * angle[1] && distortion[0] < clearAngleGain * distortion[1])
    {
      return true;
    }
    if (angle[1] > clearAngleGain * angle[0] && distortion[1] < clearAngleGain * distortion[0])
    {
      return false;
    }
    return distortion[0] < distortion[1];
  };
  // The correspondences to mesh, in order of preference; each is meshed at a range of lattice
  // scales (meshCandidate), independently of the others.
  struct Candidate
  {
    BoundaryCorrespondence correspondence;
    Shape meshedShapes[2];
    bool retry = false; // reports no progress of its own
    bool oneSidedChords = false; // meshCorresponding's
  };
  std::vector<Candidate> candidates;
  bool slitsPlaced = false;
  double alignedTurn = 0.0; // of the aligned shift
  size_t firstUnturned = 0; // the unturned candidates come last
  for (const ShiftChoice shiftChoice :
    { ShiftChoice::Aligned, ShiftChoice::LeastDistorted, ShiftChoice::Unturned })
  {
    firstUnturned = shiftChoice == ShiftChoice::Unturned ? candidates.size() : firstUnturned;
    for (const auto& [placement, withCorners] :
      { std::pair{ SlitPlacement::NearestRoomy, false }, std::pair{ SlitPlacement::Roomiest, false },
        std::pair{ SlitPlacement::Spine, false }, std::pair{ SlitPlacement::NearestRoomy, true },
        std::pair{ SlitPlacement::Roomiest, true }, std::pair{ SlitPlacement::Spine, true } })
    {
      if (placement != SlitPlacement::NearestRoomy && !slitsPlaced)
      {
        continue; // no slit: the placement changes nothing
      }
      Candidate candidate;
      BoundaryCorrespondence& correspondence = candidate.correspondence;
      if (const Status corresponded = correspondBoundaries(
            shapes[0], shapes[1], correspondence, placement, withCorners, shiftChoice);
          !corresponded.ok)
      {
        return corresponded;
      }
      if (shiftChoice == ShiftChoice::LeastDistorted &&
        (correspondence.shiftGain < clearShiftGain || !correspondence.slits.empty()))
      {
        break; // the aligned shift is about as good, or the slits matter more than the outlines
      }
      alignedTurn =
        shiftChoice == ShiftChoice::Aligned && candidates.empty() ? correspondence.turn : alignedTurn;
      if (shiftChoice == ShiftChoice::Unturned &&
        (placement != SlitPlacement::NearestRoomy || withCorners ||
          std::abs(alignedTurn) <= spinningTurn ||
          std::abs(correspondence.turn) >= std::abs(alignedTurn) - unturnedGain))
      {
        break; // one unturned candidate, where the aligned shift turns the shapes much more
      }
      if (withCorners && correspondence.cornerAnchors == 0)
      {
        break; // no corner matched: the same correspondence again
      }
      if (spacing > 0.0)
      {
        splitLongBoundaryEdges(correspondence, spacing);
      }
      slitsPlaced = !correspondence.slits.empty();
      // The same correspondence again (the roomiest place is the nearest roomy one, or the
      // corners matched are those arc length pairs anyway) meshes the same: it could not win.
      if (std::any_of(candidates.begin(), candidates.end(), [&](const Candidate& earlier) {
            return sameMeshingInput(earlier.correspondence, correspondence);
          }))
      {
        continue;
      }
      candidate.retry = !candidates.empty();
      // Slits are meshed around as thin holes of their shape, inner anchors kept clear of the
      // lattice like boundary points.
      Shape* meshedShapes = candidate.meshedShapes;
      meshedShapes[0] = shapes[0];
      meshedShapes[1] = shapes[1];
      for (int s = 0; s < 2; ++s)
      {
        for (Eigen::Index a = 0; a < shapes[s].innerAnchors.rows(); ++a)
        {
          meshedShapes[s].loops.emplace_back(shapes[s].innerAnchors.row(a));
          meshedShapes[s].anchors.emplace_back(1, shapes[s].innerAnchorIds[a]);
        }
      }
      for (const SlitPairing& pairing : correspondence.slits)
      {
        Shape& shape = meshedShapes[pairing.shape];
        shape.loops.push_back(pairing.slit.open);
        if (!shape.anchors.empty())
        {
          shape.anchors.emplace_back(static_cast<size_t>(pairing.slit.open.rows()), -1);
        }
      }
      candidates.push_back(std::move(candidate));
    }
  }

  // Coarser first (fewer points); finer only if no coarser attempt succeeds.
  const double scales[] = { 1.0, 1.4, 2.0, 2.8, 4.0, 0.7, 0.5 };
  const int attempts = static_cast<int>(std::size(scales));
  struct Placed
  {
    IsomorphicMeshes meshes;
    bool found = false;
    Status status = Status::failure("no meshing attempt was made");
    // Set when the meshes are within the budget but sharp and coarser lattices were left for
    // later (forAngle off): the attempt to go on from, and the lattice of the one before.
    int nextAttempt = 0;
    InteriorLattices lattice;
  };
  // Set once some attempt is within the budget: then no meshes over it are kept (keepBest).
  std::atomic<bool> budgetMetElsewhere{ budgetMet };
  // One candidate meshed at the scales in turn, from the attempt after placed's (a candidate's
  // first placement: none); patchDone(attemptIndex, done, count) is told of each patch meshed
  // and says whether to go on; innerHelper() gives each attempt its helper thread (or none).
  // Without forAngle, the first meshes within the budget end it (their nextAttempt set when
  // coarser lattices are left that might be less sharp).
  const auto meshCandidate = [&](const Candidate& candidate,
                               const std::function<HelperThread*()>& innerHelper,
                               const std::function<bool(int, int, int)>& patchDone, bool forAngle,
                               Placed placed) {
    const int firstAttempt = placed.nextAttempt;
    placed.nextAttempt = 0;
    IsomorphicMeshes attempt;
    InteriorLattices previousLattice = std::move(placed.lattice);
    // Meshes over the budget are kept only while none within it are known (keepBest), and in
    // place of this candidate's earlier ones only with fewer points.
    const std::function<bool(Eigen::Index)> keepable = [&](Eigen::Index points) {
      return !budgetMetElsewhere && (!placed.found || points < placed.meshes.source.rows());
    };
    for (int attemptIndex = firstAttempt; attemptIndex < attempts; ++attemptIndex)
    {
      const double scale = scales[attemptIndex];
      if (placed.found && scale < 1.0)
      {
        break;
      }
      HelperThread* const attemptHelper = innerHelper();
      InteriorLattices lattice = interiorLattices(candidate.meshedShapes, spacing, scale, attemptHelper);
      // At the automatic density a scale changes only the lattice: an attempt with the lattice
      // of the attempt before would mesh the same, and is skipped (small shapes run out of
      // lattice points early, leaving only those at their concave corners).
      if (!automatic || attemptIndex == 0 || lattice != previousLattice)
      {
        previousLattice = lattice;
        const Status tried = meshCorresponding(candidate.correspondence, options, scale,
          std::move(lattice), automatic ? budget : std::numeric_limits<Eigen::Index>::max(),
          candidate.oneSidedChords, keepable, attempt,
          [&](int done, int count) { return patchDone(attemptIndex, done, count); }, attemptHelper);
        if (tried.ok && withinBudget(attempt))
        {
          budgetMetElsewhere = true;
        }
        if (!tried.ok && tried.message == meshingAborted)
        {
          placed.status = tried;
          placed.found = false;
          return placed;
        }
        // Fewer points first; among attempts within the budget, a clearly larger smallest angle
        // (the finer lattice, tried first, otherwise stays: it resolves the strain field better).
        if (tried.ok &&
          (!placed.found ||
            (withinBudget(placed.meshes)
                ? withinBudget(attempt) && smallerAngle(attempt) > clearAngleGain * smallerAngle(placed.meshes)
                : attempt.source.rows() < placed.meshes.source.rows())))
        {
          placed.meshes = attempt;
          placed.found = true;
        }
        placed.status = placed.found ? Status::success() : tried;
      }
      // Within the budget but sharper than the angle target, a coarser lattice leaves the
      // angle splitting more of the budget: it is tried up to maximumAngleScale.
      if (placed.found &&
        (!automatic ||
          (withinBudget(placed.meshes) &&
            (smallerAngle(placed.meshes) >= targetMinimumAngle || scale >= maximumAngleScale))))
      {
        break;
      }
      if (placed.found && withinBudget(placed.meshes) && !forAngle)
      {
        placed.nextAttempt = attemptIndex + 1;
        placed.lattice = previousLattice;
        break;
      }
      if (!automatic && !placed.found && scale == 1.0)
      {
        break;
      }
    }
    return placed;
  };
  // Each attempt of the first candidate has its share of the progress; the others only check
  // for an abort. Several candidates are meshed two at a time when there is a helper thread
  // (the helper only checks the abort flag: progress is reported from the calling thread);
  // a single one uses the helper within each attempt instead, and so does the thread left with
  // the last candidates once the other has none (the calling thread then uses the helper, idle
  // again; the helper a thread of its own, as the calling thread only waits). The meshes do
  // not depend on which helpers an attempt has. The fraction never goes back.
  std::atomic<bool> aborted{ false };
  double reported = 0.0;
  const auto reportedPatchDone = [&](bool retry) {
    return [&, retry](int attemptIndex, int done, int count) {
      reported = std::max(reported,
        retry ? 1.0 - 1.0 / attempts : (attemptIndex + static_cast<double>(done) / count) / attempts);
      const bool goOn = !progress || progress(reported);
      aborted = aborted || !goOn;
      return goOn;
    };
  };
  // Several candidates stop at their first meshes within the budget (the kept one goes on
  // after keepBest); a single one goes on for the angle.
  const auto meshAll = [&](const std::vector<Candidate>& all) {
    std::vector<Placed> placements(all.size());
    const bool forAngle = all.size() == 1;
    if (helper && all.size() > 1)
    {
      std::atomic<size_t> next{ 1 }; // the calling thread takes the first candidate
      std::atomic<bool> callerDone{ false };
      std::unique_ptr<HelperThread> helpersHelper; // the helper's, once the caller is done
      const std::function<HelperThread*()> callersHelper = [&]() {
        return helper->idle() ? helper.get() : nullptr;
      };
      const std::function<HelperThread*()> helperThreadsHelper = [&]() {
        if (callerDone && !helpersHelper)
        {
          helpersHelper = std::make_unique<HelperThread>();
        }
        return helpersHelper.get();
      };
      const auto work = [&](bool reporting) {
        for (size_t c = reporting ? 0 : next++; c < all.size() && !aborted; c = next++)
        {
          placements[c] = reporting
            ? meshCandidate(all[c], callersHelper, reportedPatchDone(all[c].retry), forAngle, Placed{})
            : meshCandidate(all[c], helperThreadsHelper, [&](int, int, int) { return !aborted; },
                forAngle, Placed{});
        }
        if (reporting)
        {
          callerDone = true;
        }
      };
      helper->runBoth([&]() { work(true); }, [&]() { work(false); });
    }
    else
    {
      const std::function<HelperThread*()> ownHelper = [&]() { return helper.get(); };
      for (size_t c = 0; c < all.size() && !aborted; ++c)
      {
        placements[c] =
          meshCandidate(all[c], ownHelper, reportedPatchDone(all[c].retry), forAngle, Placed{});
      }
    }
    return placements;
  };
  Status status = Status::failure("no meshing attempt was made");
  bool found = false;
  // Over the budget, fewer points are closer to it, unless their smallest angle is clearly
  // smaller.
  const auto closerToBudget = [&](const IsomorphicMeshes& a, const IsomorphicMeshes& b) {
    return a.source.rows() < b.source.rows() && clearAngleGain * smallerAngle(a) >= smallerAngle(b);
  };
  size_t bestPlacement = 0; // of the placements last given to keepBest
  const auto keepBest = [&](std::vector<Placed>& placements) {
    for (size_t c = 0; c < placements.size(); ++c)
    {
      Placed& placed = placements[c];
      if (placed.found &&
        (!found || (withinBudget(placed.meshes) && !withinBudget(meshes)) ||
          (withinBudget(placed.meshes) && betterMeshes(placed.meshes, meshes)) ||
          (!withinBudget(meshes) && closerToBudget(placed.meshes, meshes))))
      {
        meshes = std::move(placed.meshes);
        found = true;
        bestPlacement = c;
      }
      if (!found && placed.status.message != noOneSidedChord)
      {
        status = placed.status;
      }
    }
    if (found)
    {
      status = Status::success();
    }
  };
  std::vector<Placed> placements = meshAll(candidates);
  // The unturned candidates' meshes replace the best of the others when comparable with them
  // (spinningTurn's rules), or when the others have none.
  const auto unturnedBegin = placements.begin() + static_cast<std::ptrdiff_t>(firstUnturned);
  std::vector<Placed> unturned(
    std::make_move_iterator(unturnedBegin), std::make_move_iterator(placements.end()));
  placements.resize(firstUnturned);
  keepBest(placements);
  const auto comparable = [&](const IsomorphicMeshes& m) {
    const double angle = smallerAngle(meshes);
    return withinBudget(m) && withinBudget(meshes) &&
      (angle >= targetMinimumAngle ? smallerAngle(m) >= targetMinimumAngle
                                   : unturnedAngleLoss * smallerAngle(m) >= angle) &&
      areaDistortion(m) < clearAngleGain * areaDistortion(meshes);
  };
  if (!found)
  {
    keepBest(unturned);
    bestPlacement += firstUnturned;
  }
  else
  {
    std::optional<size_t> replacement;
    for (size_t u = 0; u < unturned.size(); ++u)
    {
      if (unturned[u].found && comparable(unturned[u].meshes) &&
        (!replacement || betterMeshes(unturned[u].meshes, unturned[*replacement].meshes)))
      {
        replacement = u;
      }
    }
    if (replacement)
    {
      meshes = std::move(unturned[*replacement].meshes);
      bestPlacement = firstUnturned + *replacement;
    }
  }
  // The candidate whose meshes are kept.
  Candidate kept = found ? candidates[bestPlacement] : Candidate{};
  // The kept candidate goes on to the coarser lattices it left for the angle. The others' are
  // not meshed: a coarser lattice replaces a candidate's meshes within the budget only when
  // clearly less sharp, and on 129 of 132 sample pairs the first meshes chose as all did.
  const Placed* const keptPlacement = !found ? nullptr
    : bestPlacement < firstUnturned                ? &placements[bestPlacement]
                                                   : &unturned[bestPlacement - firstUnturned];
  if (keptPlacement && keptPlacement->nextAttempt > 0 && !aborted)
  {
    Placed start;
    start.meshes = meshes;
    start.found = true;
    start.status = Status::success();
    start.nextAttempt = keptPlacement->nextAttempt;
    start.lattice = keptPlacement->lattice;
    Placed resumed = meshCandidate(
      kept, [&]() { return helper.get(); }, reportedPatchDone(true), true, std::move(start));
    aborted = aborted || resumed.status.message == meshingAborted;
    if (resumed.found)
    {
      meshes = std::move(resumed.meshes);
    }
  }
  if (found && !withinBudget(meshes) && !aborted)
  {
    // Over the budget: a bottleneck of one shape that no chord of the other matches (a spiral's
    // arm against a disc) may have left a patch pair whose maps crowd. The best candidate again,
    // with chords across such bottlenecks (not meshed again where there is none).
    std::vector<Candidate> again(1, kept);
    again[0].oneSidedChords = true;
    again[0].retry = true;
    placements = meshAll(again);
    bestPlacement = placements.size();
    keepBest(placements);
    kept = bestPlacement < placements.size() ? again[0] : kept;
  }
  // Within the budget at the automatic density, below the angle target.
  const auto sharp = [&](const IsomorphicMeshes& m) {
    return automatic && withinBudget(m) && smallerAngle(m) < targetMinimumAngle;
  };
  // a in place of sharp meshes b: within the budget, a larger smallest angle, a distortion not
  // clearly larger.
  const auto lessSharp = [&](const IsomorphicMeshes& a, const IsomorphicMeshes& b) {
    return withinBudget(a) && smallerAngle(a) > smallerAngle(b) &&
      areaDistortion(a) < clearAngleGain * areaDistortion(b);
  };
  if (found && sharp(meshes) && !aborted)
  {
    // Within the budget but sharper than the angle target: meshCorresponding is not symmetric in
    // the two shapes (its first optimization pass relaxes the target's map from the source), and
    // a correspondence meshed the other way round can be less sharp. The kept candidate again
    // with the shapes' roles exchanged in it, taken when its smallest angle is larger and its
    // distortion not clearly larger.
    std::vector<Candidate> again(1, kept);
    exchangeRoles(again[0].correspondence);
    std::swap(again[0].meshedShapes[0], again[0].meshedShapes[1]);
    again[0].retry = true;
    std::vector<Placed> exchanged = meshAll(again);
    if (exchanged[0].found)
    {
      IsomorphicMeshes& candidateMeshes = exchanged[0].meshes;
      exchangeRoles(candidateMeshes);
      if (lessSharp(candidateMeshes, meshes))
      {
        meshes = std::move(candidateMeshes);
      }
    }
  }
  if (found && (!withinBudget(meshes) || sharp(meshes)) && !aborted && exchanging)
  {
    // Still over the budget or sharp: the meshing is not symmetric in the two shapes (the target
    // is aligned to the source, and its map from the source relaxed), and shapes over the budget
    // or sharp one way can be less so the other. The shapes again with their roles exchanged,
    // kept by the same rules.
    IsomorphicMeshes exchanged;
    const double start = reported;
    const Status exchangedStatus = meshShapes(targetShape, sourceShape, options, exchanged,
      [&](double fraction) { return !progress || progress(start + (1.0 - start) * fraction); },
      false, withinBudget(meshes), polygonSpacing);
    aborted = exchangedStatus.message == meshingAborted;
    if (exchangedStatus.ok)
    {
      exchangeRoles(exchanged);
      if (withinBudget(meshes) ? lessSharp(exchanged, meshes)
                               : withinBudget(exchanged) || closerToBudget(exchanged, meshes))
      {
        meshes = std::move(exchanged);
      }
    }
  }
  if (aborted)
  {
    return Status::failure(meshingAborted);
  }
  if (!automatic)
  {
    // The direct meshes, and the automatic density's (about as fine as asked) in their place
    // when there are no direct ones or these are clearly sharper.
    if (subdividedStatus.ok && (!found || smallerAngle(subdivided) > clearAngleGain * smallerAngle(meshes)))
    {
      meshes = std::move(subdivided);
      found = true;
    }
    meshes.pointBudget = 0;
    if (found && progress && !progress(1.0))
    {
      return Status::failure(meshingAborted);
    }
    return found ? Status::success() : subdividedStatus;
  }
  meshes.pointBudget = budget;
  if (progress && !progress(1.0))
  {
    return Status::failure(meshingAborted);
  }
  return status;
}

/// A shape with the points of its runs removed, a run being points in order along the segment
/// between their kept neighbours (its chord) and on it (within straightTolerance of the shape's
/// size) or, at least minimumCurvedRun of them, close to it (curvedRunSlope); each loop keeps
/// its anchors. removed[l][k] holds, in order, the points of loop l between its kept points k
/// and k + 1.
struct SimplifiedShape
{
  Shape shape;
  std::vector<std::vector<Points>> removed;
  int removedCount = 0;
};

/// How far off a segment a point may be and still count as on it, relative to the shape's
/// bounding-box diagonal: the rounding of single-precision coordinates (6e-8), not a curve.
constexpr double straightTolerance = 1e-6;
/// A curved run's points lie off its chord by at most this times their distance from its nearer
/// end (tan 5 degrees): seen from either end, within 5 degrees of the chord, so that the fans
/// that put them back (reinsertRemovedPoints) keep their orientation beside triangles of
/// larger angles there. Sagitta at most 2.2 % of the chord.
constexpr double curvedRunSlope = 0.08748866352592401;
/// Fewer points of a curve are not left out: a curve sampled at a point or two per 5 degrees
/// of turning (the sample letters, glyphs) gains little from it, and is meshed as given.
constexpr Eigen::Index minimumCurvedRun = 3;
/// At most this many points of a run are left out in one piece (each extension checks the
/// whole run: quadratic in its length).
constexpr Eigen::Index maximumRun = 256;

/// shape (normalized: an anchor entry for every point) with its runs reduced to their ends: the
/// straight runs, and with curved the curved ones too.
SimplifiedShape simplified(const Shape& shape, bool curved)
{
  SimplifiedShape result;
  result.shape = shape;
  result.removed.resize(shape.loops.size());
  const double tolerance = straightTolerance * boundingBoxDiagonal(shape.loops[0]);
  for (size_t l = 0; l < shape.loops.size(); ++l)
  {
    const Points& loop = shape.loops[l];
    const std::vector<int>& anchors = shape.anchors[l];
    const Eigen::Index n = loop.rows();
    const auto point = [&](Eigen::Index i) -> Eigen::Vector2d { return loop.row(i % n).transpose(); };
    const auto anchored = [&](Eigen::Index i) { return anchors[i % n] >= 0; };
    // Whether the points strictly between i and j lie in order along the segment from i to j
    // and on it, or (curved) close to it.
    const auto alongChord = [&](Eigen::Index i, Eigen::Index j, bool curved) {
      const Eigen::Vector2d a = point(i), ab = point(j) - a;
      const double length2 = ab.squaredNorm();
      double previous = 0.0;
      for (Eigen::Index k = i + 1; k < j; ++k)
      {
        const Eigen::Vector2d ak = point(k) - a;
        const double along = ak.dot(ab) / length2;
        const double off = std::abs(cross(ab, ak));
        if (anchored(k) || !(along > previous && along < 1.0) ||
          (off > tolerance * std::sqrt(length2) &&
            !(curved && off <= curvedRunSlope * length2 * std::min(along, 1.0 - along))))
        {
          return false;
        }
        previous = along;
      }
      return true;
    };
    // Start at an anchor, else at the point farthest off its neighbours' segment (a corner).
    Eigen::Index start = 0;
    double farthest = -1.0;
    for (Eigen::Index i = 0; i < n; ++i)
    {
      const Eigen::Vector2d a = point(i + n - 1), ab = point(i + 1) - a;
      const double off = anchored(i) ? std::numeric_limits<double>::infinity()
                                     : std::abs(cross(ab, point(i) - a)) / std::max(ab.squaredNorm(), 1e-300);
      if (off > farthest)
      {
        farthest = off;
        start = i;
      }
    }
    std::vector<Eigen::Index> kept{ start };
    while (kept.back() < start + n)
    {
      const auto runEnd = [&](bool curved) {
        Eigen::Index end = kept.back() + 1;
        while (end + 1 <= start + n && end + 1 - kept.back() <= maximumRun && alongChord(kept.back(), end + 1, curved))
        {
          ++end;
        }
        return end;
      };
      const Eigen::Index curvedEnd = curved ? runEnd(true) : kept.back();
      kept.push_back(curvedEnd - kept.back() - 1 >= minimumCurvedRun ? curvedEnd : runEnd(false));
    }
    kept.pop_back(); // the start again
    if (kept.size() < 3 || static_cast<Eigen::Index>(kept.size()) == n)
    {
      result.removed[l].assign(static_cast<size_t>(n), Points(0, 2));
      continue;
    }
    Points& outline = result.shape.loops[l];
    outline.resize(static_cast<Eigen::Index>(kept.size()), 2);
    std::vector<int>& keptAnchors = result.shape.anchors[l];
    keptAnchors.clear();
    for (size_t k = 0; k < kept.size(); ++k)
    {
      outline.row(static_cast<Eigen::Index>(k)) = point(kept[k]).transpose();
      keptAnchors.push_back(anchors[kept[k] % n]);
      const Eigen::Index next = k + 1 < kept.size() ? kept[k + 1] : start + n;
      Points run(next - kept[k] - 1, 2);
      for (Eigen::Index i = kept[k] + 1; i < next; ++i)
      {
        run.row(i - kept[k] - 1) = point(i).transpose();
      }
      result.removedCount += static_cast<int>(run.rows());
      result.removed[l].push_back(std::move(run));
    }
  }
  return result;
}

/// Puts the points that simplified() removed from both shapes back into meshes of the
/// simplified shapes: each on the boundary edge of the mesh that holds it (at its exact
/// position in its shape, at the same fraction of the edge in the other), the edge's triangle
/// split into a fan; a point nearer than mergeThreshold times the edge's mean spacing to a
/// point of the other shape, or to an end of the edge not exact in its own shape, becomes one
/// vertex with it. Then each boundary vertex on a chord of a shape that is not at its input
/// points goes onto that shape's outline, at the same fraction of the chord (the outline
/// between the removed points' own fractions). slidable[s] (#V flags) marks the boundary
/// vertices on shape s's outline that are not at its input points. Fails when a triangle would
/// not be valid in both meshes.
Status reinsertRemovedPoints(const std::array<SimplifiedShape, 2>& shapes, double mergeThreshold,
  IsomorphicMeshes& meshes, std::vector<char> (&slidable)[2])
{
  const Eigen::Index vertexCount = meshes.source.rows();
  std::vector<int> next(static_cast<size_t>(vertexCount), -1);
  std::map<std::pair<int, int>, int> owner; // boundary edge u -> v: its triangle
  std::vector<Eigen::Vector3i> triangles;
  for (Eigen::Index t = 0; t < meshes.triangles.rows(); ++t)
  {
    triangles.push_back(meshes.triangles.row(t).transpose());
  }
  {
    bool pinched = false;
    EdgeIndex(triangles).forEachEdge(
      [&](const EdgeKey&, const EdgeIndex::Entry* first, const EdgeIndex::Entry* last) {
        if (last - first != 1)
        {
          return;
        }
        const Eigen::Vector3i& tri = triangles[static_cast<size_t>(first->second)];
        for (int k = 0; k < 3; ++k)
        {
          const int u = tri(k), v = tri((k + 1) % 3);
          if (edgeKey(u, v) == first->first)
          {
            pinched = pinched || next[u] >= 0;
            next[u] = v;
            owner[{ u, v }] = first->second;
          }
        }
      });
    if (pinched)
    {
      return Status::failure("a boundary vertex of the simplified shapes' meshes is pinched");
    }
  }
  struct Insertion
  {
    double fraction;
    Eigen::Vector2d position[2];
    bool exact[2];
  };
  std::map<std::pair<int, int>, std::vector<Insertion>> insertions;
  // Each kept edge a -> b of each shape, from the vertex at a to the one at b, and the points
  // removed between them.
  struct Chord
  {
    int shape, from, to;
    Eigen::Vector2d a, b;
    const Points* removed;
  };
  std::vector<Chord> chords;
  Points* positions[2] = { &meshes.source, &meshes.target };
  // Per shape: the vertices at its input points, and those on its outline (not on a slit).
  std::vector<char> exact[2], onOutline[2];
  for (int s = 0; s < 2; ++s)
  {
    exact[s].assign(static_cast<size_t>(vertexCount), 0);
    onOutline[s].assign(static_cast<size_t>(vertexCount), 0);
  }
  for (int s = 0; s < 2; ++s)
  {
    const Points& V = *positions[s];
    std::map<std::pair<double, double>, int> vertexAt;
    for (Eigen::Index v = 0; v < vertexCount; ++v)
    {
      if (next[v] >= 0)
      {
        vertexAt[{ V(v, 0), V(v, 1) }] = static_cast<int>(v);
      }
    }
    const Shape& shape = shapes[s].shape;
    for (size_t l = 0; l < shape.loops.size(); ++l)
    {
      const Points& loop = shape.loops[l];
      for (Eigen::Index k = 0; k < loop.rows(); ++k)
      {
        const Points& run = shapes[s].removed[l][static_cast<size_t>(k)];
        const Eigen::Vector2d a = loop.row(k).transpose(), b = loop.row((k + 1) % loop.rows()).transpose();
        const auto from = vertexAt.find({ a.x(), a.y() }), to = vertexAt.find({ b.x(), b.y() });
        if (from == vertexAt.end() || to == vertexAt.end())
        {
          return Status::failure("a kept boundary point is not a vertex of the simplified shapes' meshes");
        }
        // The mesh's boundary vertices from a to b, and how far along ab each lies.
        std::vector<int> chain{ from->second };
        while (chain.back() != to->second && static_cast<Eigen::Index>(chain.size()) <= vertexCount)
        {
          chain.push_back(next[chain.back()]);
        }
        if (chain.back() != to->second)
        {
          return Status::failure("a boundary run of the simplified shapes' meshes is broken");
        }
        exact[s][chain.front()] = exact[s][chain.back()] = 1;
        chords.push_back({ s, chain.front(), chain.back(), a, b, &run });
        for (const int v : chain)
        {
          onOutline[s][v] = 1;
        }
        const Eigen::Vector2d ab = b - a;
        const auto along = [&](const Eigen::Vector2d& p) { return (p - a).dot(ab) / ab.squaredNorm(); };
        size_t e = 0;
        for (Eigen::Index r = 0; r < run.rows(); ++r)
        {
          const Eigen::Vector2d p = run.row(r).transpose();
          const double t = along(p);
          while (e + 2 < chain.size() && along(V.row(chain[e + 1]).transpose()) <= t)
          {
            ++e;
          }
          const int u = chain[e], v = chain[e + 1];
          const double tu = along(V.row(u).transpose()), tv = along(V.row(v).transpose());
          const double fraction = (t - tu) / (tv - tu);
          // On a vertex (one the other shape's point gave this one): the vertex takes its place.
          constexpr double coincident = 1e-9;
          if (std::abs(fraction) < coincident || std::abs(fraction - 1.0) < coincident)
          {
            const int at = std::abs(fraction) < coincident ? u : v;
            positions[s]->row(at) = p.transpose();
            exact[s][at] = 1;
            continue;
          }
          if (!(fraction > 0.0 && fraction < 1.0))
          {
            return Status::failure("a removed point falls outside its boundary edge");
          }
          Insertion insertion{ fraction, {}, {} };
          insertion.position[s] = p;
          insertion.exact[s] = true;
          insertion.position[1 - s] =
            ((1.0 - fraction) * positions[1 - s]->row(u) + fraction * positions[1 - s]->row(v)).transpose();
          insertion.exact[1 - s] = false;
          insertions[{ u, v }].push_back(insertion);
        }
      }
    }
  }
  std::vector<Eigen::Vector2d> added[2];
  // Points of the two shapes apart in what is exact: one vertex can be exact in both.
  const auto disjoint = [](const bool (&a)[2], const bool (&b)[2]) { return !(a[0] && b[0]) && !(a[1] && b[1]); };
  for (auto& [edge, list] : insertions)
  {
    std::sort(list.begin(), list.end(),
      [](const Insertion& x, const Insertion& y) { return x.fraction < y.fraction; });
    // Points of the two shapes closer to one another than mergeThreshold times the edge's mean
    // spacing become one vertex, exact in both (the paper's merge of the two point sets).
    const double mergeGap = mergeThreshold / static_cast<double>(list.size() + 1);
    std::vector<Insertion> merged;
    const auto mergeInto = [&](Insertion& into, const Insertion& insertion) {
      for (int s = 0; s < 2; ++s)
      {
        if (insertion.exact[s])
        {
          into.position[s] = insertion.position[s];
          into.exact[s] = true;
        }
      }
    };
    for (const Insertion& insertion : list)
    {
      if (!merged.empty() && insertion.fraction - merged.back().fraction < mergeGap &&
        disjoint(insertion.exact, merged.back().exact))
      {
        mergeInto(merged.back(), insertion);
      }
      else
      {
        merged.push_back(insertion);
      }
    }
    // So do a point and an end of the edge (a point of the other shape, or one that is exact in
    // neither: a boundary edge's midpoint from the optimization).
    const auto [u, v] = edge;
    const auto mergedIntoEnd = [&](int end, const Insertion& insertion) {
      Insertion at{ 0.0, { positions[0]->row(end).transpose(), positions[1]->row(end).transpose() },
        { exact[0][end] != 0, exact[1][end] != 0 } };
      if (!disjoint(at.exact, insertion.exact))
      {
        return false;
      }
      mergeInto(at, insertion);
      for (int s = 0; s < 2; ++s)
      {
        positions[s]->row(end) = at.position[s].transpose();
        exact[s][end] = at.exact[s];
      }
      return true;
    };
    if (!merged.empty() && merged.front().fraction < mergeGap && mergedIntoEnd(u, merged.front()))
    {
      merged.erase(merged.begin());
    }
    if (!merged.empty() && 1.0 - merged.back().fraction < mergeGap && mergedIntoEnd(v, merged.back()))
    {
      merged.pop_back();
    }
    if (merged.empty())
    {
      continue;
    }
    // The edge's triangle (u, v, c) becomes the fan (u, q1, c), (q1, q2, c), ..., (qk, v, c).
    const int t = owner.at(edge);
    const Eigen::Vector3i tri = triangles[static_cast<size_t>(t)];
    const int c = tri(0) != u && tri(0) != v ? tri(0) : tri(1) != u && tri(1) != v ? tri(1) : tri(2);
    std::vector<int> fan{ u };
    for (const Insertion& insertion : merged)
    {
      fan.push_back(static_cast<int>(vertexCount + static_cast<Eigen::Index>(added[0].size())));
      for (int s = 0; s < 2; ++s)
      {
        added[s].push_back(insertion.position[s]);
        exact[s].push_back(insertion.exact[s] ? 1 : 0);
        onOutline[s].push_back(1);
      }
    }
    fan.push_back(v);
    next.resize(static_cast<size_t>(vertexCount) + added[0].size(), -1);
    for (size_t f = 0; f + 1 < fan.size(); ++f)
    {
      next[static_cast<size_t>(fan[f])] = fan[f + 1];
    }
    triangles[static_cast<size_t>(t)] = Eigen::Vector3i(u, fan[1], c);
    for (size_t f = 1; f + 1 < fan.size(); ++f)
    {
      triangles.emplace_back(fan[f], fan[f + 1], c);
      meshes.patchIds.push_back(meshes.patchIds[static_cast<size_t>(t)]);
    }
    // The triangle's edge (v, c), when on the boundary, is now the last piece's; (c, u) stays
    // with the first, which keeps the triangle's index.
    if (const auto vc = owner.find({ v, c }); vc != owner.end())
    {
      vc->second = static_cast<int>(triangles.size()) - 1;
    }
  }
  for (int s = 0; s < 2; ++s)
  {
    Points& V = *positions[s];
    V.conservativeResize(vertexCount + static_cast<Eigen::Index>(added[s].size()), 2);
    for (size_t k = 0; k < added[s].size(); ++k)
    {
      V.row(vertexCount + static_cast<Eigen::Index>(k)) = added[s][k].transpose();
    }
  }
  // The vertices on a chord that are not at input points of its shape go onto the shape's
  // outline there: the polyline through the chord's removed points, each at its fraction of
  // the chord (on a straight run, within rounding of where they are).
  for (const Chord& chord : chords)
  {
    if (chord.removed->rows() == 0)
    {
      continue;
    }
    Points& V = *positions[chord.shape];
    const Eigen::Vector2d ab = chord.b - chord.a;
    const auto along = [&](const Eigen::Vector2d& p) { return (p - chord.a).dot(ab) / ab.squaredNorm(); };
    std::vector<double> fractions{ 0.0 };
    std::vector<Eigen::Vector2d> outline{ chord.a };
    for (Eigen::Index r = 0; r < chord.removed->rows(); ++r)
    {
      outline.push_back(chord.removed->row(r).transpose());
      fractions.push_back(along(outline.back()));
    }
    fractions.push_back(1.0);
    outline.push_back(chord.b);
    for (int v = next[static_cast<size_t>(chord.from)]; v != chord.to; v = next[static_cast<size_t>(v)])
    {
      if (exact[chord.shape][static_cast<size_t>(v)])
      {
        continue;
      }
      const double f = std::clamp(along(V.row(v).transpose()), 0.0, 1.0);
      const size_t piece = static_cast<size_t>(
        std::clamp<std::ptrdiff_t>(std::upper_bound(fractions.begin(), fractions.end(), f) - fractions.begin(), 1,
          static_cast<std::ptrdiff_t>(fractions.size()) - 1));
      const double w = (f - fractions[piece - 1]) / (fractions[piece] - fractions[piece - 1]);
      V.row(v) = ((1.0 - w) * outline[piece - 1] + w * outline[piece]).transpose();
    }
  }
  // A vertex close to a curve bent towards it can end up beyond it: the interior vertices of
  // folded triangles go into their stars' kernels.
  std::vector<char> fixed(next.size(), 0);
  for (size_t v = 0; v < next.size(); ++v)
  {
    fixed[v] = next[v] >= 0 || (v < meshes.anchorIds.size() && meshes.anchorIds[v] >= 0) ? 1 : 0;
  }
  for (Points* V : positions)
  {
    untangle(*V, 0.0, triangles, fixed);
  }
  meshes.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
  for (size_t t = 0; t < triangles.size(); ++t)
  {
    meshes.triangles.row(static_cast<Eigen::Index>(t)) = triangles[t].transpose();
  }
  for (int s = 0; s < 2; ++s)
  {
    slidable[s].resize(exact[s].size());
    for (size_t v = 0; v < exact[s].size(); ++v)
    {
      slidable[s][v] = onOutline[s][v] && !exact[s][v] ? 1 : 0;
    }
  }
  meshes.anchorIds.resize(static_cast<size_t>(meshes.source.rows()), -1);
  meshes.sourceBoundaryPoints += shapes[0].removedCount;
  meshes.targetBoundaryPoints += shapes[1].removedCount;
  for (Eigen::Index t = 0; t < meshes.triangles.rows(); ++t)
  {
    const int a = meshes.triangles(t, 0), b = meshes.triangles(t, 1), c = meshes.triangles(t, 2);
    if (!(triangleArea(meshes.source, a, b, c) > 0.0 && triangleArea(meshes.target, a, b, c) > 0.0))
    {
      return Status::failure("a boundary point put back inverts a triangle");
    }
  }
  return Status::success();
}

/// A point to insert into a mesh pair: its position in one of the two meshes (side 0 the
/// source, 1 the target).
struct SidedPoint
{
  int side;
  Eigen::Vector2d position;
};

/// Inserts points into the triangles that hold them, in both meshes alike: each at its
/// barycentric coordinates in its side's mesh, which place it in the same triangle of the
/// other, so that every triangle stays valid in both. A triangle is split into three at its
/// first point, the others going to the child that holds them; points outside the mesh, or
/// nearer a triangle's edge than a twentieth of the way to its opposite corner, are dropped.
/// New vertices are not pinned and get no anchor. Returns the number inserted.
int insertPoints(MeshPair& mesh, std::vector<int>& patchIds, std::vector<char>& pinned,
  const std::vector<SidedPoint>& points)
{
  constexpr double edgeClearance = 0.05;
  Triangles faces(static_cast<Eigen::Index>(mesh.triangles.size()), 3);
  for (size_t t = 0; t < mesh.triangles.size(); ++t)
  {
    faces.row(static_cast<Eigen::Index>(t)) = mesh.triangles[t].transpose();
  }
  const TriangleLocator locators[2] = { { mesh.source, faces }, { mesh.target, faces } };
  std::vector<std::vector<SidedPoint>> held(mesh.triangles.size());
  for (const SidedPoint& point : points)
  {
    Eigen::Vector3d w;
    const int t = locators[point.side].locate(point.position, w);
    if (t >= 0)
    {
      held[static_cast<size_t>(t)].push_back(point);
    }
  }
  std::vector<Eigen::Vector2d> added[2];
  const int firstNew = static_cast<int>(mesh.source.rows());
  const auto position = [&](int side, int v) -> Eigen::Vector2d {
    const Points& V = side == 0 ? mesh.source : mesh.target;
    return v < firstNew ? Eigen::Vector2d(V.row(v).transpose()) : added[side][static_cast<size_t>(v - firstNew)];
  };
  const size_t triangleCount = mesh.triangles.size();
  std::vector<std::pair<size_t, std::vector<SidedPoint>>> work; // triangle index, its points
  for (size_t t = 0; t < triangleCount; ++t)
  {
    if (held[t].empty())
    {
      continue;
    }
    work.emplace_back(t, std::move(held[t]));
    while (!work.empty())
    {
      auto [index, inside] = std::move(work.back());
      work.pop_back();
      const Eigen::Vector3i tri = mesh.triangles[index];
      const auto barycentric = [&](const SidedPoint& p) {
        const Eigen::Vector2d a = position(p.side, tri(0)), b = position(p.side, tri(1)),
                              c = position(p.side, tri(2)), q = p.position;
        const double whole = cross(b - a, c - a);
        return Eigen::Vector3d(
          cross(b - q, c - q) / whole, cross(c - q, a - q) / whole, cross(a - q, b - q) / whole);
      };
      std::optional<Eigen::Vector3d> split;
      size_t next = 0;
      for (; next < inside.size() && !split; ++next)
      {
        const Eigen::Vector3d w = barycentric(inside[next]);
        if (w.minCoeff() > edgeClearance)
        {
          split = w;
        }
      }
      if (!split)
      {
        continue;
      }
      const int m = firstNew + static_cast<int>(added[0].size());
      for (int side = 0; side < 2; ++side)
      {
        added[side].push_back((*split)(0) * position(side, tri(0)) + (*split)(1) * position(side, tri(1)) +
          (*split)(2) * position(side, tri(2)));
      }
      // Child k is the one without corner (k + 2) % 3; a point lies in the child without the
      // corner whose weight, relative to the split point's, is smallest.
      const size_t children[3] = { index, mesh.triangles.size(), mesh.triangles.size() + 1 };
      mesh.triangles[index] = Eigen::Vector3i(tri(0), tri(1), m);
      mesh.triangles.emplace_back(tri(1), tri(2), m);
      mesh.triangles.emplace_back(tri(2), tri(0), m);
      patchIds.push_back(patchIds[index]);
      patchIds.push_back(patchIds[index]);
      std::vector<SidedPoint> childPoints[3];
      for (size_t k = next; k < inside.size(); ++k)
      {
        int corner = 0;
        barycentric(inside[k]).cwiseQuotient(*split).minCoeff(&corner);
        childPoints[(corner + 1) % 3].push_back(inside[k]);
      }
      for (int k = 0; k < 3; ++k)
      {
        if (!childPoints[k].empty())
        {
          work.emplace_back(children[k], std::move(childPoints[k]));
        }
      }
    }
  }
  const Eigen::Index count = static_cast<Eigen::Index>(added[0].size());
  for (int side = 0; side < 2; ++side)
  {
    Points& V = side == 0 ? mesh.source : mesh.target;
    V.conservativeResize(firstNew + count, 2);
    for (Eigen::Index k = 0; k < count; ++k)
    {
      V.row(firstNew + k) = added[side][static_cast<size_t>(k)].transpose();
    }
  }
  pinned.resize(static_cast<size_t>(firstNew + count), 0);
  return static_cast<int>(count);
}

/// Interior points of one spacing.
struct LatticeLevel
{
  double spacing = 0.0;
  std::vector<Eigen::Vector2d> points;
};

/// A shape's interior lattice at spacing, graded towards a finer boundary: bands along the
/// boundary of lattices at half, a quarter, ... of it (each band from half its spacing to its
/// spacing away from the boundary), down to twice the boundary's spacing. Coarsest first.
std::vector<LatticeLevel> gradedLattice(const Shape& shape, double spacing)
{
  std::vector<LatticeLevel> levels{ { spacing, latticePoints(shape, spacing) } };
  const double finest = 2.0 * boundarySpacing(shape);
  for (double h = 0.5 * spacing; h >= finest; h *= 0.5)
  {
    levels.push_back({ h, latticePoints(shape, h, h) });
  }
  return levels;
}

/// Meshes with boundary points put back (reinsertRemovedPoints) refined: the points of the
/// lattice levels (positions in the mesh of side, 0 the source, 1 the target; coarsest first),
/// each at least half its level's spacing from every vertex there and every point taken before,
/// inserted (insertPoints) and quality flips; then rounds in which the triangles
/// sharper than the angle target get their longest edge split (splitSharpTriangles), with a
/// flip and a smoothing pass, up to pointBudget points; then the optimization's passes.
void refineReinserted(IsomorphicMeshes& meshes, const std::vector<char> (&slidable)[2], int side,
  const std::vector<LatticeLevel>& levels, Eigen::Index pointBudget)
{
  std::vector<char> pinned;
  std::set<EdgeKey> borders;
  MeshPair pair = finishedPair(meshes, pinned, borders);
  {
    // Vertices and points taken bucketed by cells of the coarsest spacing, for the clearance test.
    const double spacing = levels.front().spacing;
    std::map<std::pair<long, long>, std::vector<Eigen::Vector2d>> cells;
    const auto cellOf = [&](const Eigen::Vector2d& p) {
      return std::pair<long, long>(std::lround(std::floor(p.x() / spacing)), std::lround(std::floor(p.y() / spacing)));
    };
    const Points& V = side == 0 ? pair.source : pair.target;
    for (Eigen::Index v = 0; v < V.rows(); ++v)
    {
      const Eigen::Vector2d p = V.row(v).transpose();
      cells[cellOf(p)].push_back(p);
    }
    const auto clear = [&](const Eigen::Vector2d& p, double radius) {
      const auto [cx, cy] = cellOf(p);
      for (long x = cx - 1; x <= cx + 1; ++x)
      {
        for (long y = cy - 1; y <= cy + 1; ++y)
        {
          const auto cell = cells.find({ x, y });
          if (cell != cells.end() && std::any_of(cell->second.begin(), cell->second.end(),
                                       [&](const Eigen::Vector2d& q) { return (q - p).norm() < radius; }))
          {
            return false;
          }
        }
      }
      return true;
    };
    std::vector<SidedPoint> points;
    for (const LatticeLevel& level : levels)
    {
      for (const Eigen::Vector2d& p : level.points)
      {
        if (clear(p, 0.5 * level.spacing))
        {
          points.push_back({ side, p });
          cells[cellOf(p)].push_back(p);
        }
      }
    }
    insertPoints(pair, meshes.patchIds, pinned, points);
  }
  flipPass(pair, borders, true);
  constexpr int maximumRounds = 40;
  for (int round = 0; round < maximumRounds && pair.source.rows() < pointBudget; ++round)
  {
    if (splitSharpTriangles(pair, meshes.patchIds, borders, pinned, targetMinimumAngleSine,
          pointBudget - pair.source.rows()) == 0)
    {
      break;
    }
    flipPass(pair, borders, true, 1);
    smooth(pair.source, pair.sourceArea, pair.triangles, pinned);
    smooth(pair.target, pair.targetArea, pair.triangles, pinned);
  }
  optimizeMeshPair(pair, borders, pinned, slidable, optimizationPasses, true);
  storePair(pair, meshes);
  meshes.anchorIds.resize(static_cast<size_t>(meshes.source.rows()), -1);
  meshes.sourceMinimumAngle = minimumAngle(meshes.source, meshes.triangles);
  meshes.targetMinimumAngle = minimumAngle(meshes.target, meshes.triangles);
  meshes.pointBudget = pointBudget;
}

/// meshShapes at the options; at the automatic density, meshes of coarse polygons (either shape)
/// sharper than the angle target are made again with the long boundary edges split and the
/// lattice made at polygonSpacingScale times the larger areaSpacing of the two shapes, and kept
/// within the point budget when sharper (clearly, with more points): the automatic lattice of
/// H Sans Mono -> z Sans (12 and 10 points) leaves 24 points at 7.6 degrees, the split edges
/// 33 at 20.4.
Status meshWithPolygonSpacing(const Shape& sourceShape, const Shape& targetShape,
  const IsomorphicMeshOptions& options, IsomorphicMeshes& meshes, const ProgressCallback& progress)
{
  Shape shapes[2] = { sourceShape, targetShape };
  const bool polygons = options.targetEdgeLength == 0.0 && normalizeShape(shapes[0], "source").ok &&
    normalizeShape(shapes[1], "target").ok && (coarsePolygon(shapes[0]) || coarsePolygon(shapes[1]));
  const double share = polygons ? 0.5 : 1.0;
  const Status status = meshShapes(sourceShape, targetShape, options, meshes,
    [&](double fraction) { return !progress || progress(share * fraction); }, true, false);
  const auto withinBudget = [](const IsomorphicMeshes& m) { return m.source.rows() <= m.pointBudget; };
  if (!polygons || (!status.ok && status.message == meshingAborted) ||
    (status.ok && withinBudget(meshes) && smallerAngle(meshes) >= targetMinimumAngle))
  {
    return status.ok && progress && !progress(1.0) ? Status::failure(meshingAborted) : status;
  }
  IsomorphicMeshes split;
  const Status splitStatus = meshShapes(sourceShape, targetShape, options, split,
    [&](double fraction) { return !progress || progress(share * (1.0 + fraction)); }, true, false,
    polygonSpacingScale * std::max(areaSpacing(shapes[0]), areaSpacing(shapes[1])));
  if (!splitStatus.ok && splitStatus.message == meshingAborted)
  {
    return splitStatus;
  }
  // Kept when sharper, and clearly so if it has more points (a morph's cost grows with them).
  if (splitStatus.ok && withinBudget(split) &&
    (!status.ok || !withinBudget(meshes) ||
      smallerAngle(split) > (split.source.rows() > meshes.source.rows() ? clearAngleGain : 1.0) * smallerAngle(meshes)))
  {
    meshes = std::move(split);
    return splitStatus;
  }
  return status;
}

} // namespace

Status buildIsomorphicMeshes(const Shape& sourceShape, const Shape& targetShape,
  const IsomorphicMeshOptions& options, IsomorphicMeshes& meshes, const ProgressCallback& progress)
{
  // Outlines mostly of runs on or close to a chord (densely sampled polygons and curves) are
  // meshed first without the runs' inner points (far fewer points), which are then put back:
  // with the straight runs left out, and with the curved ones too where that leaves out more.
  Shape shapes[2] = { sourceShape, targetShape };
  std::vector<std::array<SimplifiedShape, 2>> simplifications;
  int boundary = 0;
  if (options.targetEdgeLength == 0.0 && normalizeShape(shapes[0], "source").ok &&
    normalizeShape(shapes[1], "target").ok)
  {
    for (int s = 0; s < 2; ++s)
    {
      for (const Points& loop : shapes[s].loops)
      {
        boundary += static_cast<int>(loop.rows());
      }
    }
    int mostRemoved = 0;
    for (const bool curved : { false, true })
    {
      std::array<SimplifiedShape, 2> simple = { simplified(shapes[0], curved), simplified(shapes[1], curved) };
      const int removed = simple[0].removedCount + simple[1].removedCount;
      if (removed > mostRemoved && 2 * removed >= boundary)
      {
        simplifications.push_back(std::move(simple));
        mostRemoved = removed;
      }
    }
  }
  if (simplifications.empty())
  {
    return meshWithPolygonSpacing(sourceShape, targetShape, options, meshes, progress);
  }
  // Each simplification in turn (until one reaches the angle target) meshed, its points put
  // back and the meshes refined, once with each shape's lattice (each suits the spacing of its
  // own shape) at each lattice scale until one reaches the angle target, on two threads when
  // there are two. The meshes of the largest smallest angle within the budget are kept;
  // coarseAngle is the largest smallest angle of the simplified shapes' own meshes.
  IsomorphicMeshes reinserted;
  bool found = false; // reinserted holds meshes within the budget
  double coarseAngle = 0.0;
  const std::unique_ptr<HelperThread> helper = helperThreadFor(options);
  const double share = 0.5 / static_cast<double>(simplifications.size());
  for (size_t k = 0; k < simplifications.size() && !(found && smallerAngle(reinserted) >= targetMinimumAngle); ++k)
  {
    const std::array<SimplifiedShape, 2>& simple = simplifications[k];
    IsomorphicMeshes coarse;
    const Status meshed = meshShapes(simple[0].shape, simple[1].shape, options, coarse,
      [&](double fraction) { return !progress || progress(share * (static_cast<double>(k) + fraction)); }, true,
      false);
    if (!meshed.ok && meshed.message == meshingAborted)
    {
      return meshed;
    }
    coarseAngle = std::max(coarseAngle, meshed.ok ? smallerAngle(coarse) : 0.0);
    std::vector<char> slidable[2];
    if (!meshed.ok || !reinsertRemovedPoints(simple, options.mergeThreshold, coarse, slidable).ok)
    {
      continue;
    }
    const auto sharper = [&](const IsomorphicMeshes& a, const IsomorphicMeshes& b) {
      return smallerAngle(a) < smallerAngle(b);
    };
    std::vector<IsomorphicMeshes> refined;
    for (const double scale : reinsertedLatticeScales)
    {
      if (!refined.empty() &&
        smallerAngle(*std::max_element(refined.begin(), refined.end(), sharper)) >= targetMinimumAngle)
      {
        break;
      }
      refined.insert(refined.end(), 2, coarse);
      IsomorphicMeshes* const pair = &refined[refined.size() - 2];
      forBothShapes(helper.get(), [&](int side) {
        const double spacing = scale * interiorSpacing(shapes[side], 0.0);
        refineReinserted(pair[side], slidable, side, gradedLattice(shapes[side], spacing), 2 * boundary);
      });
    }
    IsomorphicMeshes& better = *std::max_element(refined.begin(), refined.end(), sharper);
    if (better.source.rows() <= better.pointBudget && (!found || smallerAngle(better) > smallerAngle(reinserted)))
    {
      reinserted = std::move(better);
      found = true;
    }
  }
  // Kept when at the angle target, or not clearly sharper than the simplified shapes' meshes
  // (the best of them); else the outlines are meshed as they are too, and the larger smallest
  // angle within the budget kept.
  if (found &&
    (smallerAngle(reinserted) >= targetMinimumAngle || clearAngleGain * smallerAngle(reinserted) >= coarseAngle))
  {
    meshes = std::move(reinserted);
    return progress && !progress(1.0) ? Status::failure(meshingAborted) : Status::success();
  }
  const Status direct = meshShapes(sourceShape, targetShape, options, meshes,
    [&](double fraction) { return !progress || progress(0.5 + 0.5 * fraction); }, true, false);
  if (found && direct.message != meshingAborted &&
    (!direct.ok || meshes.source.rows() > meshes.pointBudget || smallerAngle(reinserted) > smallerAngle(meshes)))
  {
    meshes = std::move(reinserted);
    return Status::success();
  }
  return direct;
}

double minimumAngle(const Points& V, const Triangles& T)
{
  double smallest = 1.0;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
  {
    smallest = std::min(smallest, smallestAngleSine(V, T(t, 0), T(t, 1), T(t, 2)));
  }
  return std::asin(smallest) * 180.0 / pi;
}
} // namespace strainmorph
