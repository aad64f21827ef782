#include "IsomorphicMesh.h"

#include "BoundaryCorrespondence.h"
#include "MeanValueEmbedding.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <queue>
#include <set>
#include <sstream>

namespace strainmorph
{
namespace
{
constexpr double pi = 3.14159265358979323846;
constexpr int maximumRefinementRounds = 40;
/// Refinement gives up when the points outnumber the patch boundary this many times.
constexpr size_t maximumGrowth = 12;

double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  return a(0) * b(1) - a(1) * b(0);
}

double triangleArea(const Points& V, int a, int b, int c)
{
  return 0.5 * cross(V.row(b) - V.row(a), V.row(c) - V.row(a));
}

double triangleMinimumAngle(const Points& V, int a, int b, int c)
{
  const int ids[3] = { a, b, c };
  double smallest = pi;
  for (int k = 0; k < 3; ++k)
  {
    const Eigen::Vector2d u = V.row(ids[(k + 1) % 3]) - V.row(ids[k]);
    const Eigen::Vector2d v = V.row(ids[(k + 2) % 3]) - V.row(ids[k]);
    smallest = std::min(smallest, std::atan2(std::abs(cross(u, v)), u.dot(v)));
  }
  return smallest;
}

/// Distance from p to segment ab.
double segmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  const Eigen::Vector2d d = b - a;
  const double t = std::clamp((p - a).dot(d) / std::max(d.squaredNorm(), 1e-300), 0.0, 1.0);
  return (p - a - t * d).norm();
}

/// One shape prepared for meshing: vertices are the boundary points (loops one after the
/// other), then the cut points, then interior points.
struct ShapeMesh
{
  Points vertices;
  std::vector<int> loopStart; // size #loops + 1, into the boundary ids
  int boundaryCount = 0;
  int cutCount = 0;
  Triangles triangles;
  std::vector<std::pair<int, int>> constraints;
};

/// Hexagonal lattice points of spacing h inside shape, at least h/2 from its boundary.
std::vector<Eigen::Vector2d> latticePoints(const Shape& shape, double h)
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
  for (double y = lo(1) + 0.5 * rowStep; y < hi(1); y += rowStep, ++row)
  {
    for (double x = lo(0) + (row % 2 ? 0.5 * h : 0.0) + 0.25 * h; x < hi(0); x += h)
    {
      const Eigen::Vector2d p(x, y);
      if (!insideShape(shape, p))
      {
        continue;
      }
      const Eigen::Array2i c = cellOf(p);
      bool clear = true;
      for (int gx = std::max(0, c(0) - 1); gx <= std::min(nx - 1, c(0) + 1) && clear; ++gx)
      {
        for (int gy = std::max(0, c(1) - 1); gy <= std::min(ny - 1, c(1) + 1) && clear; ++gy)
        {
          for (const auto& [a, b] : grid[gx * ny + gy])
          {
            if (segmentDistance(p, a, b) < 0.5 * h)
            {
              clear = false;
              break;
            }
          }
        }
      }
      if (clear)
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
  for (const Points& loop : shape.loops)
  {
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

/// Vertex adjacency of a triangulation.
std::vector<std::vector<int>> adjacency(Eigen::Index vertexCount, const Triangles& T)
{
  std::vector<std::vector<int>> neighbours(static_cast<size_t>(vertexCount));
  for (Eigen::Index t = 0; t < T.rows(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      neighbours[T(t, k)].push_back(T(t, (k + 1) % 3));
      neighbours[T(t, (k + 1) % 3)].push_back(T(t, k));
    }
  }
  for (auto& list : neighbours)
  {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }
  return neighbours;
}

/// Shortest edge paths from start: boundary vertices (ids < boundaryCount) other than start
/// are reached but not passed through; blocked vertices are never entered.
void shortestPaths(const Points& V, const std::vector<std::vector<int>>& neighbours, int start,
  int boundaryCount, const std::vector<char>& blocked, std::vector<double>& distance,
  std::vector<int>& parent)
{
  distance.assign(neighbours.size(), std::numeric_limits<double>::infinity());
  parent.assign(neighbours.size(), -1);
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  distance[start] = 0.0;
  queue.emplace(0.0, start);
  while (!queue.empty())
  {
    const auto [d, v] = queue.top();
    queue.pop();
    if (d > distance[v] || (v != start && v < boundaryCount))
    {
      continue;
    }
    for (const int w : neighbours[v])
    {
      if (blocked[w])
      {
        continue;
      }
      const double nd = d + (V.row(v) - V.row(w)).norm();
      if (nd < distance[w])
      {
        distance[w] = nd;
        parent[w] = v;
        queue.emplace(nd, w);
      }
    }
  }
}

struct Cut
{
  int outer;  // boundary id on the outer loop
  int hole;   // boundary id on the hole
  int first;  // first cut point id; the cut runs outer, first .. first + count - 1, hole
  int count;
};

/// Chooses a cut from hole h to the outer loop in both shapes: the pair of corresponding
/// boundary points joined by the shortest interior edge paths (relative to each shape's size),
/// and returns both paths (as positions, from the outer loop to the hole).
bool chooseCut(const ShapeMesh* meshes[2], const std::vector<char>* blocked[2], int hole,
  const std::vector<std::vector<int>> neighbours[2], Points paths[2], int& outerId, int& holeId,
  std::vector<int> pathIds[2])
{
  const int begin = meshes[0]->loopStart[hole], end = meshes[0]->loopStart[hole + 1];
  const int outerEnd = meshes[0]->loopStart[1];
  const int candidates = std::min(end - begin, 16);
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> distance[2];
  std::vector<int> parent[2];
  std::vector<int> bestParent[2];
  for (int c = 0; c < candidates; ++c)
  {
    const int b = begin + (c * (end - begin)) / candidates;
    for (int s = 0; s < 2; ++s)
    {
      shortestPaths(meshes[s]->vertices, neighbours[s], b, meshes[s]->boundaryCount, *blocked[s],
        distance[s], parent[s]);
    }
    const double scale[2] = { boundingBoxDiagonal(meshes[0]->vertices),
      boundingBoxDiagonal(meshes[1]->vertices) };
    for (int a = 0; a < outerEnd; ++a)
    {
      if ((*blocked[0])[a] || (*blocked[1])[a])
      {
        continue;
      }
      const double score = distance[0][a] / scale[0] + distance[1][a] / scale[1];
      if (score < best)
      {
        best = score;
        outerId = a;
        holeId = b;
        bestParent[0] = parent[0];
        bestParent[1] = parent[1];
      }
    }
  }
  if (!std::isfinite(best))
  {
    return false;
  }
  for (int s = 0; s < 2; ++s)
  {
    pathIds[s].clear();
    for (int v = outerId; v != -1; v = bestParent[s][v])
    {
      pathIds[s].push_back(v);
    }
    paths[s].resize(static_cast<Eigen::Index>(pathIds[s].size()), 2);
    for (size_t k = 0; k < pathIds[s].size(); ++k)
    {
      paths[s].row(static_cast<Eigen::Index>(k)) = meshes[s]->vertices.row(pathIds[s][k]);
    }
  }
  return true;
}

/// The disk made by cutting a shape mesh open along its cuts, and its boundary walk.
struct Disk
{
  Points vertices;               // shape vertices, then copies of cut vertices
  Triangles triangles;
  std::vector<int> original;     // for each disk vertex, its shape vertex id
  std::vector<int> walk;         // counter-clockwise boundary walk, disk vertex ids
};

Disk cutOpen(const ShapeMesh& mesh, const std::vector<Cut>& cuts)
{
  Disk disk;
  disk.vertices = mesh.vertices;
  disk.triangles = mesh.triangles;
  disk.original.resize(static_cast<size_t>(mesh.vertices.rows()));
  for (size_t v = 0; v < disk.original.size(); ++v)
  {
    disk.original[v] = static_cast<int>(v);
  }
  std::vector<std::vector<int>> incident(static_cast<size_t>(mesh.vertices.rows()));
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      incident[mesh.triangles(t, k)].push_back(static_cast<int>(t));
    }
  }
  std::map<int, int> copyOf; // shape vertex -> its right-side copy
  std::map<int, const Cut*> cutAt;
  for (const Cut& cut : cuts)
  {
    std::vector<int> path{ cut.outer };
    for (int k = 0; k < cut.count; ++k)
    {
      path.push_back(cut.first + k);
    }
    path.push_back(cut.hole);
    cutAt[cut.outer] = &cut;
    for (size_t k = 0; k < path.size(); ++k)
    {
      const int v = path[k];
      const int prev = k > 0 ? path[k - 1] : -1;
      const int next = k + 1 < path.size() ? path[k + 1] : -1;
      // Seed: the triangle left of the directed cut edge at v.
      const int from = next >= 0 ? v : prev, to = next >= 0 ? next : v;
      std::vector<char> left(incident[v].size(), 0);
      std::vector<int> stack;
      for (size_t i = 0; i < incident[v].size(); ++i)
      {
        const auto tri = disk.triangles.row(incident[v][i]);
        for (int c = 0; c < 3; ++c)
        {
          if (mesh.triangles(incident[v][i], c) == from && mesh.triangles(incident[v][i], (c + 1) % 3) == to)
          {
            left[i] = 1;
            stack.push_back(static_cast<int>(i));
          }
        }
        (void)tri;
      }
      // Flood around v across edges (v, w) that are not cut edges.
      while (!stack.empty())
      {
        const int i = stack.back();
        stack.pop_back();
        const auto tri = mesh.triangles.row(incident[v][i]);
        for (int c = 0; c < 3; ++c)
        {
          const int w = tri(c);
          if (w == v || w == prev || w == next)
          {
            continue;
          }
          for (size_t j = 0; j < incident[v].size(); ++j)
          {
            if (left[j])
            {
              continue;
            }
            const auto other = mesh.triangles.row(incident[v][j]);
            if ((other.array() == w).any())
            {
              left[j] = 1;
              stack.push_back(static_cast<int>(j));
            }
          }
        }
      }
      const int copy = static_cast<int>(disk.vertices.rows());
      disk.vertices.conservativeResize(copy + 1, 2);
      disk.vertices.row(copy) = mesh.vertices.row(v);
      disk.original.push_back(v);
      copyOf[v] = copy;
      for (size_t i = 0; i < incident[v].size(); ++i)
      {
        if (!left[i])
        {
          for (int c = 0; c < 3; ++c)
          {
            if (disk.triangles(incident[v][i], c) == v)
            {
              disk.triangles(incident[v][i], c) = copy;
            }
          }
        }
      }
    }
  }
  const int outerEnd = mesh.loopStart[1];
  for (int x = 0; x < outerEnd; ++x)
  {
    disk.walk.push_back(x);
    const auto found = cutAt.find(x);
    if (found == cutAt.end())
    {
      continue;
    }
    const Cut& cut = *found->second;
    for (int k = 0; k < cut.count; ++k)
    {
      disk.walk.push_back(cut.first + k);
    }
    disk.walk.push_back(cut.hole);
    int loop = 1;
    while (mesh.loopStart[loop + 1] <= cut.hole)
    {
      ++loop;
    }
    const int begin = mesh.loopStart[loop], size = mesh.loopStart[loop + 1] - begin;
    for (int k = 1; k < size; ++k)
    {
      disk.walk.push_back(begin + (cut.hole - begin + k) % size);
    }
    disk.walk.push_back(copyOf[cut.hole]);
    for (int k = cut.count - 1; k >= 0; --k)
    {
      disk.walk.push_back(copyOf[cut.first + k]);
    }
    disk.walk.push_back(copyOf[cut.outer]);
  }
  return disk;
}

/// A point of the merged triangulation in the n-gon and where it lands in each shape.
struct MergedPoint
{
  Eigen::Vector2d disk;
  int finalId;
};

/// The shape position of disk-embedding point p: barycentric interpolation of the disk
/// triangle that contains it.
Eigen::Vector2d mapBack(const TriangleLocator& locator, const Disk& disk, const Eigen::Vector2d& p)
{
  Eigen::Vector3d w;
  // Outside the embedding only by rounding: the nearest triangle's clamped coordinates do.
  const int found = locator.locate(p, w);
  (void)found;
  Eigen::Vector2d q = Eigen::Vector2d::Zero();
  int t = locator.lastTriangle();
  for (int k = 0; k < 3; ++k)
  {
    q += w(k) * disk.vertices.row(disk.triangles(t, k)).transpose();
  }
  return q;
}

/// Triangles (final ids) and both meshes' positions; edge-flip and validity helpers.
struct MeshPair
{
  Points source;
  Points target;
  std::vector<Eigen::Vector3i> triangles;
  double sourceArea = 0.0; // degeneracy thresholds
  double targetArea = 0.0;

  bool valid(int a, int b, int c) const
  {
    return a != b && b != c && a != c && triangleArea(source, a, b, c) > sourceArea &&
      triangleArea(target, a, b, c) > targetArea;
  }
  bool valid(const Eigen::Vector3i& t) const { return valid(t(0), t(1), t(2)); }
  double quality(const Eigen::Vector3i& t) const
  {
    return std::min(triangleMinimumAngle(source, t(0), t(1), t(2)),
      triangleMinimumAngle(target, t(0), t(1), t(2)));
  }
};

using EdgeKey = std::pair<int, int>;
EdgeKey edgeKey(int a, int b)
{
  return { std::min(a, b), std::max(a, b) };
}

std::map<EdgeKey, std::vector<int>> edgeMap(const std::vector<Eigen::Vector3i>& triangles)
{
  std::map<EdgeKey, std::vector<int>> edges;
  for (size_t t = 0; t < triangles.size(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      edges[edgeKey(triangles[t](k), triangles[t]((k + 1) % 3))].push_back(static_cast<int>(t));
    }
  }
  return edges;
}

/// The two triangles made by flipping the edge shared by triangles s and t, or false.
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

/// Flips edges (not in fixed) while a flip makes invalid triangles valid or, when improve is
/// set, raises the smaller minimum angle of the two triangles in both meshes.
int flipPass(MeshPair& mesh, const std::set<EdgeKey>& fixed, bool improve)
{
  int flips = 0;
  for (int pass = 0; pass < 8; ++pass)
  {
    int passFlips = 0;
    std::map<EdgeKey, std::vector<int>> edges = edgeMap(mesh.triangles);
    std::vector<char> touched(mesh.triangles.size(), 0);
    for (const auto& [edge, owners] : edges)
    {
      if (owners.size() != 2 || fixed.count(edge) || touched[owners[0]] || touched[owners[1]])
      {
        continue;
      }
      const Eigen::Vector3i& s = mesh.triangles[owners[0]];
      const Eigen::Vector3i& t = mesh.triangles[owners[1]];
      Eigen::Vector3i a, b;
      if (!flipped(s, t, edge, a, b) || !mesh.valid(a) || !mesh.valid(b) ||
        edges.count(edgeKey(a(0), a(2))))
      {
        continue;
      }
      const bool wasValid = mesh.valid(s) && mesh.valid(t);
      const bool better = !wasValid ||
        (improve &&
          std::min(mesh.quality(a), mesh.quality(b)) >
            std::min(mesh.quality(s), mesh.quality(t)) + 1e-9);
      if (!better)
      {
        continue;
      }
      mesh.triangles[owners[0]] = a;
      mesh.triangles[owners[1]] = b;
      touched[owners[0]] = touched[owners[1]] = 1;
      ++passFlips;
    }
    flips += passFlips;
    if (passFlips == 0)
    {
      break;
    }
  }
  return flips;
}

template <typename... Parts>
Status failure(const Parts&... parts)
{
  std::ostringstream message;
  (message << ... << parts);
  return Status::failure(message.str());
}

/// Interior point spacing for a shape: the requested one, else about as many interior points
/// as boundary points, never finer than the boundary spacing.
double interiorSpacing(const Shape& shape, double requested)
{
  if (requested > 0.0)
  {
    return requested;
  }
  double perimeter = 0.0, area = 0.0;
  Eigen::Index count = 0;
  for (const Points& loop : shape.loops)
  {
    perimeter += polygonPerimeter(loop);
    area += polygonArea(loop); // holes are clockwise: they subtract
    count += loop.rows();
  }
  const double boundarySpacing = perimeter / static_cast<double>(count);
  // A hexagonal lattice of spacing h has one point per 0.866 h^2: aim at count points.
  return std::max(boundarySpacing, std::sqrt(std::abs(area) / (0.866 * static_cast<double>(count))));
}

/// A point of the merged triangulation in the n-gon, with its position in each shape.
struct NgonPoint
{
  Eigen::Vector2d disk;
  Eigen::Vector2d position[2];
  /// Final vertex id for boundary and cut points, -1 for interior points.
  int finalId = -1;
};

/// Moves free vertices (ids >= firstFree) of one mesh to their neighbours' centroid when that
/// keeps every incident triangle valid in that mesh and does not lower its smallest angle.
void smooth(Points& V, double minimumArea, const std::vector<Eigen::Vector3i>& triangles,
  int firstFree)
{
  std::vector<std::vector<int>> incident(static_cast<size_t>(V.rows()));
  for (size_t t = 0; t < triangles.size(); ++t)
  {
    for (int k = 0; k < 3; ++k)
    {
      incident[triangles[t](k)].push_back(static_cast<int>(t));
    }
  }
  for (int v = firstFree; v < V.rows(); ++v)
  {
    Eigen::Vector2d centroid = Eigen::Vector2d::Zero();
    double before = pi;
    int count = 0;
    for (const int t : incident[v])
    {
      const Eigen::Vector3i& tri = triangles[t];
      before = std::min(before, triangleMinimumAngle(V, tri(0), tri(1), tri(2)));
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
    double after = pi;
    bool valid = true;
    for (const int t : incident[v])
    {
      const Eigen::Vector3i& tri = triangles[t];
      valid = valid && triangleArea(V, tri(0), tri(1), tri(2)) > minimumArea;
      after = std::min(after, triangleMinimumAngle(V, tri(0), tri(1), tri(2)));
    }
    if (!valid || after < before)
    {
      V.row(v) = old;
    }
  }
}

/// Meshes two normalized shapes with corresponding boundaries; lattice spacings are the
/// automatic (or requested) ones times spacingScale.
Status meshCorresponding(const Shape (&shapes)[2], const BoundaryCorrespondence& correspondence,
  const IsomorphicMeshOptions& options, double spacingScale, IsomorphicMeshes& meshes)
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
      for (int v = mesh.loopStart[l]; v < mesh.loopStart[l + 1]; ++v)
      {
        mesh.constraints.emplace_back(v, v + 1 < mesh.loopStart[l + 1] ? v + 1 : mesh.loopStart[l]);
      }
    }
  }
  const int boundaryCount = initial[0].boundaryCount;

  // Interior lattice points, and a first triangulation of each shape to trace cuts in.
  std::vector<Eigen::Vector2d> lattice[2];
  std::vector<std::vector<int>> neighbours[2];
  for (int s = 0; s < 2; ++s)
  {
    lattice[s] = latticePoints(
      shapes[s], spacingScale * interiorSpacing(shapes[s], options.targetEdgeLength));
    ShapeMesh& mesh = initial[s];
    mesh.vertices.conservativeResize(boundaryCount + static_cast<Eigen::Index>(lattice[s].size()), 2);
    for (size_t k = 0; k < lattice[s].size(); ++k)
    {
      mesh.vertices.row(boundaryCount + static_cast<Eigen::Index>(k)) = lattice[s][k].transpose();
    }
    mesh.triangles = constrainedDelaunay(mesh.vertices, mesh.constraints);
    neighbours[s] = adjacency(mesh.vertices.rows(), mesh.triangles);
  }

  // Cuts: each hole joined to the outer loop by corresponding interior paths.
  std::vector<Cut> cuts;
  std::vector<Eigen::Vector2d> cutPoints[2];
  std::vector<char> blocked[2] = { std::vector<char>(initial[0].vertices.rows(), 0),
    std::vector<char>(initial[1].vertices.rows(), 0) };
  for (size_t hole = 1; hole < correspondence.loops.size(); ++hole)
  {
    const ShapeMesh* pair[2] = { &initial[0], &initial[1] };
    const std::vector<char>* block[2] = { &blocked[0], &blocked[1] };
    Points paths[2];
    std::vector<int> pathIds[2];
    Cut cut;
    if (!chooseCut(pair, block, static_cast<int>(hole), neighbours, paths, cut.outer, cut.hole,
          pathIds))
    {
      return failure("no cut joins hole ", hole, " to the outer boundary in both shapes");
    }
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
  }
  const int cutCount = static_cast<int>(cutPoints[0].size());
  const int fixedCount = boundaryCount + cutCount;

  // Final triangulation of each shape: boundary, cut points, the lattice points not on a cut.
  Disk disks[2];
  Points embeddings[2];
  for (int s = 0; s < 2; ++s)
  {
    ShapeMesh mesh;
    mesh.loopStart = initial[s].loopStart;
    mesh.boundaryCount = boundaryCount;
    mesh.cutCount = cutCount;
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
    mesh.triangles = constrainedDelaunay(mesh.vertices, mesh.constraints);
    disks[s] = cutOpen(mesh, cuts);
    embeddings[s] = meanValueEmbedding(disks[s].vertices, disks[s].triangles, disks[s].walk);
    int folded = 0;
    for (Eigen::Index t = 0; t < disks[s].triangles.rows(); ++t)
    {
      const auto tri = disks[s].triangles.row(t);
      folded += triangleArea(embeddings[s], tri(0), tri(1), tri(2)) > 0.0 ? 0 : 1;
    }
    if (!embeddings[s].allFinite() || folded > 0)
    {
      return failure("internal error: the mean-value parameterization of the ",
        s == 0 ? "source" : "target", " patch folds ", folded, " of its ",
        disks[s].triangles.rows(), " triangles");
    }
  }
  if (disks[0].walk.size() != disks[1].walk.size())
  {
    return failure("internal error: the two patch boundaries differ in length");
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
    for (Eigen::Index v = fixedCount; v < static_cast<Eigen::Index>(disks[s].original.size()); ++v)
    {
      if (disks[s].original[v] != v)
      {
        continue; // a copy of a cut vertex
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
  const double areaScale[2] = { 1e-12 * std::pow(boundingBoxDiagonal(initial[0].vertices), 2),
    1e-12 * std::pow(boundingBoxDiagonal(initial[1].vertices), 2) };
  MeshPair ngonMesh;
  std::vector<int> invalid;
  size_t previousInvalid = std::numeric_limits<size_t>::max();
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
    const Triangles triangles = constrainedDelaunay(disk, ngonEdges);
    ngonMesh.triangles.clear();
    for (Eigen::Index t = 0; t < triangles.rows(); ++t)
    {
      ngonMesh.triangles.emplace_back(triangles.row(t).transpose());
    }
    flipPass(ngonMesh, {}, false);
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
    previousInvalid = invalid.size();
    std::set<EdgeKey> split;
    for (const int t : invalid)
    {
      const Eigen::Vector3i& tri = ngonMesh.triangles[t];
      int longest = 0;
      for (int k = 1; k < 3; ++k)
      {
        if ((disk.row(tri(k)) - disk.row(tri((k + 1) % 3))).squaredNorm() >
          (disk.row(tri(longest)) - disk.row(tri((longest + 1) % 3))).squaredNorm())
        {
          longest = k;
        }
      }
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
    return failure("could not make valid isomorphic meshes: ", invalid.size(),
      " triangles stay inverted after refinement; shapes this different in their concavities "
      "need a dissection into several patches, which this version does not make yet");
  }

  // Close the cuts: n-gon points -> final vertex ids (boundary, cut points, then interior).
  std::vector<int> finalId(points.size());
  int next = fixedCount;
  for (size_t k = 0; k < points.size(); ++k)
  {
    finalId[k] = points[k].finalId >= 0 ? points[k].finalId : next++;
  }
  MeshPair result;
  result.source.resize(next, 2);
  result.target.resize(next, 2);
  result.sourceArea = areaScale[0];
  result.targetArea = areaScale[1];
  for (size_t k = 0; k < points.size(); ++k)
  {
    result.source.row(finalId[k]) = points[k].position[0].transpose();
    result.target.row(finalId[k]) = points[k].position[1].transpose();
  }
  for (const Eigen::Vector3i& t : ngonMesh.triangles)
  {
    result.triangles.emplace_back(finalId[t(0)], finalId[t(1)], finalId[t(2)]);
  }

  if (options.optimize)
  {
    for (int pass = 0; pass < 4; ++pass)
    {
      flipPass(result, {}, true);
      smooth(result.source, areaScale[0], result.triangles, boundaryCount);
      smooth(result.target, areaScale[1], result.triangles, boundaryCount);
    }
    flipPass(result, {}, true);
  }

  meshes = IsomorphicMeshes{};
  meshes.source = result.source;
  meshes.target = result.target;
  meshes.triangles.resize(static_cast<Eigen::Index>(result.triangles.size()), 3);
  for (size_t t = 0; t < result.triangles.size(); ++t)
  {
    meshes.triangles.row(static_cast<Eigen::Index>(t)) = result.triangles[t].transpose();
  }
  meshes.anchorIds.assign(static_cast<size_t>(next), -1);
  std::copy(anchorIds.begin(), anchorIds.end(), meshes.anchorIds.begin());
  meshes.patches = 1;
  meshes.patchIds.assign(result.triangles.size(), 0);
  for (int s = 0; s < 2; ++s)
  {
    for (const Points& loop : shapes[s].loops)
    {
      (s == 0 ? meshes.sourceBoundaryPoints : meshes.targetBoundaryPoints) +=
        static_cast<int>(loop.rows());
    }
  }
  meshes.sourceMinimumAngle = minimumAngle(meshes.source, meshes.triangles);
  meshes.targetMinimumAngle = minimumAngle(meshes.target, meshes.triangles);
  return Status::success();
}

} // namespace

Status buildIsomorphicMeshes(const Shape& sourceShape, const Shape& targetShape,
  const IsomorphicMeshOptions& options, IsomorphicMeshes& meshes)
{
  if (!(options.targetEdgeLength >= 0.0) || !std::isfinite(options.targetEdgeLength))
  {
    return failure("the target edge length must be 0 (automatic) or positive, not ",
      options.targetEdgeLength);
  }
  if (!(options.mergeThreshold >= 0.0 && options.mergeThreshold <= 1.0))
  {
    return failure("the merge threshold must lie in [0, 1], not ", options.mergeThreshold);
  }
  Shape shapes[2] = { sourceShape, targetShape };
  for (int s = 0; s < 2; ++s)
  {
    const Status status = normalizeShape(shapes[s], s == 0 ? "source" : "target");
    if (!status.ok)
    {
      return status;
    }
  }
  BoundaryCorrespondence correspondence;
  if (const Status status = correspondBoundaries(shapes[0], shapes[1], correspondence); !status.ok)
  {
    return status;
  }

  // At the automatic density, coarsen the interior lattice until the meshes have at most twice
  // as many points as the two boundaries together (the paper's economy), keeping the smallest.
  const bool automatic = options.targetEdgeLength == 0.0;
  int budget = 0;
  for (const Shape& shape : shapes)
  {
    for (const Points& loop : shape.loops)
    {
      budget += 2 * static_cast<int>(loop.rows());
    }
  }
  Status status = Status::failure("no meshing attempt was made");
  IsomorphicMeshes attempt;
  bool found = false;
  for (const double scale : { 1.0, 1.4, 2.0, 2.8, 4.0 })
  {
    const Status tried = meshCorresponding(shapes, correspondence, options, scale, attempt);
    if (tried.ok && (!found || attempt.source.rows() < meshes.source.rows()))
    {
      meshes = attempt;
      found = true;
    }
    status = found ? Status::success() : tried;
    if (!automatic || (found && meshes.source.rows() <= budget))
    {
      break;
    }
  }
  return status;
}

double minimumAngle(const Points& V, const Triangles& T)
{
  double smallest = pi;
  for (Eigen::Index t = 0; t < T.rows(); ++t)
  {
    smallest = std::min(smallest, triangleMinimumAngle(V, T(t, 0), T(t, 1), T(t, 2)));
  }
  return smallest * 180.0 / pi;
}
} // namespace strainmorph
