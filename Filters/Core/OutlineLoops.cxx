#include "OutlineLoops.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <functional>
#include <set>
#include <sstream>
#include <unordered_map>
#include <unordered_set>
#include <utility>

namespace strainmorph
{
namespace
{
/// An edge by its two points, the smaller id first.
using Edge = std::pair<long long, long long>;

Edge undirected(long long a, long long b)
{
  return a < b ? Edge{ a, b } : Edge{ b, a };
}

struct PairHash
{
  template <typename T>
  size_t operator()(const std::pair<T, T>& pair) const
  {
    const size_t first = std::hash<T>()(pair.first);
    return first ^ (std::hash<T>()(pair.second) + 0x9e3779b97f4a7c15ULL + (first << 6) + (first >> 2));
  }
};

/// The bits of x, with -0 as +0 so that the two are one position.
std::uint64_t positionBits(double x)
{
  const double normalized = x + 0.0;
  std::uint64_t bits;
  std::memcpy(&bits, &normalized, sizeof bits);
  return bits;
}

/// For each point, the first point at its position.
std::vector<long long> representatives(const Points& positions)
{
  std::unordered_map<std::pair<std::uint64_t, std::uint64_t>, long long, PairHash> first;
  std::vector<long long> result(static_cast<size_t>(positions.rows()));
  for (Eigen::Index p = 0; p < positions.rows(); ++p)
  {
    const auto key = std::make_pair(positionBits(positions(p, 0)), positionBits(positions(p, 1)));
    result[static_cast<size_t>(p)] = first.emplace(key, p).first->second;
  }
  return result;
}

/// ids as representatives, repeated consecutive points dropped, and a last point that repeats
/// the first.
std::vector<long long> cleaned(const std::vector<long long>& ids, const std::vector<long long>& representative)
{
  std::vector<long long> result;
  result.reserve(ids.size());
  for (const long long id : ids)
  {
    result.push_back(representative[static_cast<size_t>(id)]);
  }
  result.erase(std::unique(result.begin(), result.end()), result.end());
  while (result.size() > 1 && result.front() == result.back())
  {
    result.pop_back();
  }
  return result;
}

std::string pointName(const Points& positions, long long p)
{
  std::ostringstream name;
  name << "point " << p << " (" << positions(p, 0) << ", " << positions(p, 1) << ")";
  return name.str();
}

/// Chains edges (each at most once) into loops, each starting with the first of its edges in
/// starts, in that edge's direction. Every point must be on exactly two edges.
Status chainLoops(const Points& positions, const std::vector<Edge>& starts,
  std::vector<std::vector<long long>>& loops)
{
  std::unordered_map<long long, std::vector<long long>> neighbours;
  std::unordered_set<Edge, PairHash> seen;
  for (const auto& [a, b] : starts)
  {
    if (seen.insert(undirected(a, b)).second)
    {
      neighbours[a].push_back(b);
      neighbours[b].push_back(a);
    }
  }
  for (const auto& edge : starts)
  {
    for (const long long p : { edge.first, edge.second })
    {
      const size_t degree = neighbours[p].size();
      if (degree == 1)
      {
        return failureOf("has an open loop: its lines end at ", pointName(positions, p));
      }
      if (degree > 2)
      {
        return failureOf("has loops that touch or cross: ", degree, " of its boundary edges meet at ",
          pointName(positions, p));
      }
    }
  }
  std::unordered_set<Edge, PairHash> used;
  for (const auto& [start, second] : starts)
  {
    if (!used.insert(undirected(start, second)).second)
    {
      continue;
    }
    std::vector<long long> loop{ start };
    long long previous = start;
    long long current = second;
    while (current != start)
    {
      loop.push_back(current);
      const std::vector<long long>& around = neighbours[current];
      const long long next = around[0] == previous ? around[1] : around[0];
      used.insert(undirected(current, next));
      previous = current;
      current = next;
    }
    loops.push_back(std::move(loop));
  }
  return Status::success();
}

/// loop rotated to start at its smallest id, in the direction that is lexicographically
/// smaller: equal for loops that are the same either way round.
std::vector<long long> canonicalLoop(const std::vector<long long>& loop)
{
  std::vector<long long> forwards(loop);
  std::rotate(forwards.begin(), std::min_element(forwards.begin(), forwards.end()), forwards.end());
  std::vector<long long> backwards(forwards.rbegin(), forwards.rend());
  std::rotate(backwards.begin(), backwards.end() - 1, backwards.end());
  return std::min(forwards, backwards);
}
} // namespace

Status findOutlineLoops(const Points& positions, const PointIdLists& polygons,
  const PointIdLists& polylines, OutlineLoops& result)
{
  result = OutlineLoops();
  result.representative = representatives(positions);
  std::vector<std::vector<long long>> cleanPolygons;
  for (const std::vector<long long>& polygon : polygons)
  {
    cleanPolygons.push_back(cleaned(polygon, result.representative));
  }
  // Polygons are a mesh when two share an edge (a polygon that repeats another is one loop).
  std::set<std::vector<long long>> distinctPolygons;
  std::vector<char> cell(cleanPolygons.size(), 0); // whether a polygon is a cell of a mesh
  std::unordered_map<Edge, int, PairHash> polygonsOfEdge;
  bool mesh = false;
  for (size_t c = 0; c < cleanPolygons.size(); ++c)
  {
    const std::vector<long long>& polygon = cleanPolygons[c];
    cell[c] = polygon.size() >= 3 && distinctPolygons.insert(canonicalLoop(polygon)).second;
    if (!cell[c])
    {
      continue;
    }
    for (size_t k = 0; k < polygon.size(); ++k)
    {
      mesh = ++polygonsOfEdge[undirected(polygon[k], polygon[(k + 1) % polygon.size()])] > 1 || mesh;
    }
  }
  std::vector<std::vector<long long>> loops;
  if (mesh)
  {
    std::vector<Edge> boundary;
    for (size_t c = 0; c < cleanPolygons.size(); ++c)
    {
      if (!cell[c])
      {
        continue;
      }
      const std::vector<long long>& polygon = cleanPolygons[c];
      for (size_t k = 0; k < polygon.size(); ++k)
      {
        const Edge edge{ polygon[k], polygon[(k + 1) % polygon.size()] };
        const int cells = polygonsOfEdge[undirected(edge.first, edge.second)];
        if (cells > 2)
        {
          return failureOf("is a mesh with an edge in ", cells, " cells, from ",
            pointName(positions, edge.first), " to ", pointName(positions, edge.second));
        }
        if (cells == 1)
        {
          boundary.push_back(edge);
        }
      }
    }
    const Status chained = chainLoops(positions, boundary, loops);
    if (!chained.ok)
    {
      return chained;
    }
  }
  else
  {
    loops = cleanPolygons;
  }
  std::vector<Edge> lineEdges;
  for (const std::vector<long long>& line : polylines)
  {
    std::vector<long long> points;
    for (const long long id : line)
    {
      points.push_back(result.representative[static_cast<size_t>(id)]);
    }
    points.erase(std::unique(points.begin(), points.end()), points.end());
    for (size_t k = 0; k + 1 < points.size(); ++k)
    {
      lineEdges.emplace_back(points[k], points[k + 1]);
    }
  }
  const Status chained = chainLoops(positions, lineEdges, loops);
  if (!chained.ok)
  {
    return chained;
  }
  std::set<std::vector<long long>> kept;
  std::unordered_set<long long> onLoops;
  for (std::vector<long long>& loop : loops)
  {
    if (loop.size() < 3 || kept.insert(canonicalLoop(loop)).second)
    {
      onLoops.insert(loop.begin(), loop.end());
      result.loops.push_back(std::move(loop));
    }
  }
  if (mesh)
  {
    for (const std::vector<long long>& polygon : cleanPolygons)
    {
      for (const long long p : polygon)
      {
        if (onLoops.insert(p).second)
        {
          result.interiorPoints.push_back(p);
        }
      }
    }
  }
  return Status::success();
}
} // namespace strainmorph
