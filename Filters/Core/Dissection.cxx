#include "Dissection.h"

#include "MeshPair.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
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
/// The shortest-path-tree paths from end back to the tree's root in both shapes, as vertex ids
/// and positions.
void tracePaths(const ShapeMesh* meshes[2], const std::vector<int> (&parents)[2], int end,
  Points paths[2], std::vector<int> pathIds[2])
{
  for (int s = 0; s < 2; ++s)
  {
    pathIds[s].clear();
    for (int v = end; v != -1; v = parents[s][v])
    {
      pathIds[s].push_back(v);
    }
    paths[s].resize(static_cast<Eigen::Index>(pathIds[s].size()), 2);
    for (size_t k = 0; k < pathIds[s].size(); ++k)
    {
      paths[s].row(static_cast<Eigen::Index>(k)) = meshes[s]->vertices.row(pathIds[s][k]);
    }
  }
}

/// Arc length from point 0 of the outer loop to each of its points, and the loop's length.
std::vector<double> outerArcLengths(const ShapeMesh& mesh, double& perimeter)
{
  const int n = mesh.loopStart[1];
  std::vector<double> arc(static_cast<size_t>(n), 0.0);
  for (int v = 1; v < n; ++v)
  {
    arc[v] = arc[v - 1] + (mesh.vertices.row(v) - mesh.vertices.row(v - 1)).norm();
  }
  perimeter = arc[n - 1] + (mesh.vertices.row(0) - mesh.vertices.row(n - 1)).norm();
  return arc;
}
} // namespace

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

void shortestPaths(const Points& V, const std::vector<std::vector<int>>& neighbours, int start,
  int boundaryCount, const std::vector<char>& blocked, double radius, std::vector<double>& distance,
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
    if (d > radius)
    {
      break;
    }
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


bool chooseCut(const ShapeMesh* meshes[2], const std::vector<char>* blocked[2],
  const std::vector<int>& holeCandidates, const std::vector<char>& ends,
  const std::vector<std::vector<int>> neighbours[2], Points paths[2], int& outerId, int& holeId,
  std::vector<int> pathIds[2], HelperThread* helper)
{
  double best = std::numeric_limits<double>::infinity();
  std::vector<double> distance[2];
  std::vector<int> parent[2];
  std::vector<int> bestParent[2];
  const double scale[2] = { boundingBoxDiagonal(meshes[0]->vertices),
    boundingBoxDiagonal(meshes[1]->vertices) };
  for (const int b : holeCandidates)
  {
    if ((*blocked[0])[b] || (*blocked[1])[b])
    {
      continue;
    }
    // Each shape's term alone must stay below the best score.
    forBothShapes(helper, [&](int s) {
      shortestPaths(meshes[s]->vertices, neighbours[s], b, meshes[s]->boundaryCount, *blocked[s],
        best * scale[s], distance[s], parent[s]);
    });
    for (int a = 0; a < static_cast<int>(ends.size()); ++a)
    {
      if (!ends[a])
      {
        continue;
      }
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
  tracePaths(meshes, bestParent, outerId, paths, pathIds);
  return true;
}

bool chooseChord(const ShapeMesh* meshes[2], const std::vector<char>* blocked[2],
  const std::vector<std::vector<int>> neighbours[2], double maximumRatio, double oneSidedRatio,
  Points paths[2], int& fromId, int& toId, std::vector<int> pathIds[2], bool& oneSided,
  HelperThread* helper)
{
  constexpr int candidateCount = 24;
  constexpr double minimumSeparation = 0.15; // of the perimeter, on both sides
  const int n = meshes[0]->loopStart[1];
  double perimeter[2];
  const std::vector<double> arc[2] = { outerArcLengths(*meshes[0], perimeter[0]),
    outerArcLengths(*meshes[1], perimeter[1]) };
  // Two-sided chords score their larger ratio, below maximumRatio; one-sided ones maximumRatio
  // plus their smaller ratio, so that any two-sided chord comes first.
  double best = maximumRatio + oneSidedRatio;
  bool found = false;
  std::vector<double> distance[2];
  std::vector<int> parent[2];
  std::vector<int> bestParent[2];
  for (int c = 0; c < std::min(n, candidateCount); ++c)
  {
    const int a = (c * n) / std::min(n, candidateCount);
    if ((*blocked[0])[a] || (*blocked[1])[a])
    {
      continue;
    }
    // A chord that could win is shorter than the largest ratio that could win times the
    // boundary it separates, at most half the perimeter.
    const double winningRatio = best < maximumRatio ? best : oneSidedRatio > 0.0 ? 1.0 : maximumRatio;
    forBothShapes(helper, [&](int s) {
      shortestPaths(meshes[s]->vertices, neighbours[s], a, meshes[s]->boundaryCount, *blocked[s],
        winningRatio * perimeter[s] / 2.0, distance[s], parent[s]);
    });
    for (int b = 0; b < n; ++b)
    {
      if (b == a || (*blocked[0])[b] || (*blocked[1])[b])
      {
        continue;
      }
      double ratios[2];
      for (int s = 0; s < 2; ++s)
      {
        const double along = std::abs(arc[s][b] - arc[s][a]);
        const double separated = std::min(along, perimeter[s] - along);
        ratios[s] = separated < minimumSeparation * perimeter[s]
          ? std::numeric_limits<double>::infinity()
          : distance[s][b] / separated;
      }
      const double larger = std::max(ratios[0], ratios[1]);
      const double ratio = larger < maximumRatio ? larger
        : larger < 1.0 ? maximumRatio + std::min(ratios[0], ratios[1])
                       : std::numeric_limits<double>::infinity();
      if (ratio < best)
      {
        best = ratio;
        found = true;
        fromId = b;
        toId = a;
        bestParent[0] = parent[0];
        bestParent[1] = parent[1];
      }
    }
  }
  if (found)
  {
    oneSided = best >= maximumRatio;
    tracePaths(meshes, bestParent, fromId, paths, pathIds);
  }
  return found;
}

std::vector<Disk> splitIntoPatches(const ShapeMesh& mesh)
{
  std::set<EdgeKey> constrained;
  for (const auto& [a, b] : mesh.constraints)
  {
    constrained.insert(edgeKey(a, b));
  }
  std::vector<Eigen::Vector3i> all;
  for (Eigen::Index t = 0; t < mesh.triangles.rows(); ++t)
  {
    all.emplace_back(mesh.triangles.row(t).transpose());
  }
  const EdgeIndex edges(all);
  std::vector<int> label(all.size(), -1);
  int labels = 0;
  for (size_t seed = 0; seed < all.size(); ++seed)
  {
    if (label[seed] >= 0)
    {
      continue;
    }
    std::vector<int> stack{ static_cast<int>(seed) };
    label[seed] = labels;
    while (!stack.empty())
    {
      const int t = stack.back();
      stack.pop_back();
      for (int k = 0; k < 3; ++k)
      {
        const EdgeKey e = edgeKey(all[t](k), all[t]((k + 1) % 3));
        if (constrained.count(e))
        {
          continue;
        }
        const auto [first, last] = edges.owners(e);
        for (auto entry = first; entry != last; ++entry)
        {
          if (label[entry->second] < 0)
          {
            label[entry->second] = labels;
            stack.push_back(entry->second);
          }
        }
      }
    }
    ++labels;
  }
  std::vector<Disk> disks(static_cast<size_t>(labels));
  for (int l = 0; l < labels; ++l)
  {
    Disk& disk = disks[l];
    std::map<int, int> local;
    std::vector<Eigen::Vector3i> triangles;
    for (size_t t = 0; t < all.size(); ++t)
    {
      if (label[t] != l)
      {
        continue;
      }
      Eigen::Vector3i tri;
      for (int k = 0; k < 3; ++k)
      {
        const auto [it, inserted] = local.emplace(all[t](k), static_cast<int>(local.size()));
        if (inserted)
        {
          disk.original.push_back(all[t](k));
        }
        tri(k) = it->second;
      }
      triangles.push_back(tri);
    }
    disk.vertices.resize(static_cast<Eigen::Index>(disk.original.size()), 2);
    for (size_t v = 0; v < disk.original.size(); ++v)
    {
      disk.vertices.row(static_cast<Eigen::Index>(v)) = mesh.vertices.row(disk.original[v]);
    }
    disk.triangles.resize(static_cast<Eigen::Index>(triangles.size()), 3);
    std::set<std::pair<int, int>> directed;
    for (size_t t = 0; t < triangles.size(); ++t)
    {
      disk.triangles.row(static_cast<Eigen::Index>(t)) = triangles[t].transpose();
      for (int k = 0; k < 3; ++k)
      {
        directed.emplace(triangles[t](k), triangles[t]((k + 1) % 3));
      }
    }
    // Boundary edges have no reverse twin; with the patch on their left they run
    // counter-clockwise. A disk has exactly one leaving each boundary vertex.
    std::map<int, int> nextOf;
    bool simple = true;
    for (const auto& [u, v] : directed)
    {
      if (!directed.count({ v, u }))
      {
        simple = simple && nextOf.emplace(u, v).second;
      }
    }
    if (!simple || nextOf.empty())
    {
      continue;
    }
    // Start at the smallest shape id so both shapes walk a patch from the same vertex.
    int start = nextOf.begin()->first;
    for (const auto& [u, v] : nextOf)
    {
      start = disk.original[u] < disk.original[start] ? u : start;
    }
    int v = start;
    do
    {
      disk.walk.push_back(v);
      const auto found = nextOf.find(v);
      v = found == nextOf.end() ? -1 : found->second;
    } while (v != start && v >= 0 && disk.walk.size() <= nextOf.size());
    if (v != start || disk.walk.size() != nextOf.size())
    {
      disk.walk.clear();
    }
  }
  return disks;
}
} // namespace meshing
} // namespace strainmorph
