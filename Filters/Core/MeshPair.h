/**
 * @file MeshPair.h
 * @brief Two triangle meshes of one connectivity in the making (the isomorphic meshing's
 * internals): triangle measures, per-vertex lists, the edge index, and the pair itself.
 *
 * Internal to IsomorphicMesh.cxx and the files it is split into (namespace meshing).
 */
#ifndef strainmorph_MeshPair_h
#define strainmorph_MeshPair_h

#include "Mesh.h"

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <utility>
#include <vector>

namespace strainmorph
{
namespace meshing
{
constexpr double pi = 3.14159265358979323846;

inline double cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b)
{
  return a(0) * b(1) - a(1) * b(0);
}

inline double triangleArea(const Points& V, int a, int b, int c)
{
  return 0.5 * cross(V.row(b) - V.row(a), V.row(c) - V.row(a));
}

/// The sine of a triangle's smallest angle (at most 60 degrees, so the sine orders triangles as
/// the angle does, without a trigonometric call).
inline double smallestAngleSine(const Points& V, int a, int b, int c)
{
  // The smallest angle is the one opposite the shortest edge (law of sines); its sides are the
  // other two edges.
  const Eigen::Vector2d ab = (V.row(b) - V.row(a)).transpose();
  const Eigen::Vector2d bc = (V.row(c) - V.row(b)).transpose();
  const Eigen::Vector2d ca = (V.row(a) - V.row(c)).transpose();
  const double lengths[3] = { bc.squaredNorm(), ca.squaredNorm(), ab.squaredNorm() }; // opposite a, b, c
  // The first shortest, as a scan of corners 0, 1, 2 finds it.
  const int corner = lengths[1] < lengths[0] ? (lengths[2] < lengths[1] ? 2 : 1)
                                             : (lengths[2] < lengths[0] ? 2 : 0);
  // Twice the area from the corner's two sides, as rounded at that corner.
  const Eigen::Vector2d* sides[3][2] = { { &ab, &ca }, { &bc, &ab }, { &ca, &bc } };
  return std::abs(cross(*sides[corner][0], *sides[corner][1])) /
    std::max(std::sqrt(lengths[(corner + 1) % 3] * lengths[(corner + 2) % 3]), 1e-300);
}

/// The corner k of triangle tri whose edge to corner k + 1 is the longest at positions V.
inline int longestEdge(const Points& V, const Eigen::Vector3i& tri)
{
  int longest = 0;
  for (int k = 1; k < 3; ++k)
  {
    if ((V.row(tri(k)) - V.row(tri((k + 1) % 3))).squaredNorm() >
      (V.row(tri(longest)) - V.row(tri((longest + 1) % 3))).squaredNorm())
    {
      longest = k;
    }
  }
  return longest;
}

/// Lists per vertex, stored one after another (compressed rows): the list of vertex v is the
/// range lists[v]. Built once from the triangles, without an allocation per vertex.
template <class Item>
class VertexLists
{
public:
  /// For each triangle t in order and each corner k, make(t, k) ends the list of vertex
  /// triangles[t](k); vertexCount exceeds every vertex id.
  template <class Make>
  VertexLists(size_t vertexCount, const std::vector<Eigen::Vector3i>& triangles, Make make)
    : start(vertexCount + 1, 0)
  {
    for (const Eigen::Vector3i& tri : triangles)
    {
      for (int k = 0; k < 3; ++k)
      {
        ++start[tri(k) + 1];
      }
    }
    std::partial_sum(start.begin(), start.end(), start.begin());
    items.resize(static_cast<size_t>(start.back()));
    std::vector<int> fill(start.begin(), start.end() - 1);
    for (size_t t = 0; t < triangles.size(); ++t)
    {
      for (int k = 0; k < 3; ++k)
      {
        items[fill[triangles[t](k)]++] = make(t, k);
      }
    }
  }

  struct Range
  {
    const Item* first;
    const Item* last;
    const Item* begin() const { return first; }
    const Item* end() const { return last; }
    bool empty() const { return first == last; }
  };
  Range operator[](int v) const { return { items.data() + start[v], items.data() + start[v + 1] }; }

private:
  std::vector<int> start;
  std::vector<Item> items;
};

/// The triangles incident to each vertex, in triangle order.
inline VertexLists<int> incidentTriangles(size_t vertexCount, const std::vector<Eigen::Vector3i>& triangles)
{
  return { vertexCount, triangles, [](size_t t, int) { return static_cast<int>(t); } };
}

/// Each vertex's incident triangles as their two other corners, in counter-clockwise order
/// after it.
inline VertexLists<std::pair<int, int>> starCorners(
  size_t vertexCount, const std::vector<Eigen::Vector3i>& triangles)
{
  return { vertexCount, triangles, [&](size_t t, int k) {
            return std::pair{ triangles[t]((k + 1) % 3), triangles[t]((k + 2) % 3) };
          } };
}

using EdgeKey = std::pair<int, int>;
inline EdgeKey edgeKey(int a, int b)
{
  return { std::min(a, b), std::max(a, b) };
}

/// The triangles on each edge: (edge, triangle) pairs sorted by edge, then triangle.
class EdgeIndex
{
public:
  using Entry = std::pair<EdgeKey, int>;

  explicit EdgeIndex(const std::vector<Eigen::Vector3i>& triangles)
  {
    // A counting sort by the edge's first vertex, then a sort of each (short) bucket: the order
    // of a full sort, in linear time (indexes are rebuilt on every flip pass).
    int vertexCount = 0;
    for (const Eigen::Vector3i& t : triangles)
    {
      vertexCount = std::max(vertexCount, t.maxCoeff() + 1);
    }
    std::vector<int> bucketStart(static_cast<size_t>(vertexCount) + 1, 0);
    for (const Eigen::Vector3i& t : triangles)
    {
      for (int k = 0; k < 3; ++k)
      {
        ++bucketStart[edgeKey(t(k), t((k + 1) % 3)).first + 1];
      }
    }
    std::partial_sum(bucketStart.begin(), bucketStart.end(), bucketStart.begin());
    entries.resize(3 * triangles.size());
    std::vector<int> fill(bucketStart.begin(), bucketStart.end() - 1);
    for (size_t t = 0; t < triangles.size(); ++t)
    {
      for (int k = 0; k < 3; ++k)
      {
        const EdgeKey key = edgeKey(triangles[t](k), triangles[t]((k + 1) % 3));
        entries[fill[key.first]++] = Entry{ key, static_cast<int>(t) };
      }
    }
    for (int v = 0; v < vertexCount; ++v)
    {
      std::sort(entries.begin() + bucketStart[v], entries.begin() + bucketStart[v + 1]);
    }
  }

  /// The entries of edge e, [first, last); empty when e is no edge.
  std::pair<const Entry*, const Entry*> owners(const EdgeKey& e) const
  {
    const auto first = std::lower_bound(entries.begin(), entries.end(), Entry{ e, -1 });
    auto last = first;
    while (last != entries.end() && last->first == e)
    {
      ++last;
    }
    return { entries.data() + (first - entries.begin()), entries.data() + (last - entries.begin()) };
  }

  bool contains(const EdgeKey& e) const
  {
    const auto [first, last] = owners(e);
    return first != last;
  }

  /// The index with the entries removed (each present) taken out and added put in: the same
  /// as an index built anew from the triangles so changed, in one merge.
  void replace(std::vector<Entry> removed, std::vector<Entry> added)
  {
    std::sort(removed.begin(), removed.end());
    std::sort(added.begin(), added.end());
    std::vector<Entry> kept;
    kept.reserve(entries.size() - removed.size() + added.size());
    auto gone = removed.cbegin();
    auto next = added.cbegin();
    for (const Entry& entry : entries)
    {
      if (gone != removed.cend() && *gone == entry)
      {
        ++gone;
        continue;
      }
      for (; next != added.cend() && *next < entry; ++next)
      {
        kept.push_back(*next);
      }
      kept.push_back(entry);
    }
    kept.insert(kept.end(), next, added.cend());
    entries.swap(kept);
  }

  /// Calls f(edge, first, last) for every edge in order, with its entries [first, last).
  template <typename F>
  void forEachEdge(F f) const
  {
    for (size_t i = 0; i < entries.size();)
    {
      size_t j = i + 1;
      while (j < entries.size() && entries[j].first == entries[i].first)
      {
        ++j;
      }
      f(entries[i].first, entries.data() + i, entries.data() + j);
      i = j;
    }
  }

private:
  std::vector<Entry> entries;
};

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
  /// The sines of the triangle's smallest angle in the source and in the target.
  Eigen::Vector2d qualities(const Eigen::Vector3i& t) const
  {
    return { smallestAngleSine(source, t(0), t(1), t(2)), smallestAngleSine(target, t(0), t(1), t(2)) };
  }
  double quality(const Eigen::Vector3i& t) const { return qualities(t).minCoeff(); }
};
} // namespace meshing
} // namespace strainmorph

#endif
