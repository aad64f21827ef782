#include "MeshValidation.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <utility>
#include <vector>

namespace strainmorph
{
namespace
{

Status checkIds(const Cells& cells, Eigen::Index vertexCount)
{
  if (cells.rows() == 0)
  {
    return failureOf("the meshes have no cells");
  }
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    const int n = cellSize(cells, c);
    for (int k = 0; k < n; ++k)
    {
      if (cells(c, k) < 0 || cells(c, k) >= vertexCount)
      {
        return failureOf("cell ", c, " refers to point ", cells(c, k), " but there are ",
          vertexCount, " points");
      }
      for (int m = 0; m < k; ++m)
      {
        if (cells(c, m) == cells(c, k))
        {
          return failureOf("cell ", c, " uses point ", cells(c, k), " twice");
        }
      }
    }
  }
  return Status::success();
}

Status checkFinite(const Points& V, const char* name)
{
  for (Eigen::Index v = 0; v < V.rows(); ++v)
  {
    if (!V.row(v).allFinite())
    {
      return failureOf(name, " point ", v, " has a non-finite coordinate");
    }
  }
  return Status::success();
}

int findRoot(std::vector<int>& parent, int i)
{
  while (parent[i] != i)
  {
    i = parent[i] = parent[parent[i]];
  }
  return i;
}

/// Whether the mesh on source positions V (#V by 2) is one edge-connected piece using every point.
Status checkConnected(const Cells& cells, const Points& V)
{
  const Eigen::Index vertexCount = V.rows();
  std::vector<char> used(static_cast<size_t>(vertexCount), 0);
  std::vector<int> parent(static_cast<size_t>(cells.rows()));
  std::iota(parent.begin(), parent.end(), 0);
  std::map<std::pair<int, int>, int> edgeOwner;
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    const int n = cellSize(cells, c);
    for (int k = 0; k < n; ++k)
    {
      used[cells(c, k)] = 1;
      const int p = cells(c, k);
      const int q = cells(c, (k + 1) % n);
      const auto [it, inserted] =
        edgeOwner.emplace(std::make_pair(std::min(p, q), std::max(p, q)), static_cast<int>(c));
      if (!inserted)
      {
        parent[findRoot(parent, static_cast<int>(c))] = findRoot(parent, it->second);
      }
    }
  }
  for (Eigen::Index v = 0; v < vertexCount; ++v)
  {
    if (!used[v])
    {
      return failureOf("point ", v, " is not used by any cell (only the points of cells have a "
        "strain to follow: remove unused points first, e.g. with vtkCleanPolyData or "
        "ParaView's Clean filter)");
    }
  }
  int pieces = 0;
  for (size_t c = 0; c < parent.size(); ++c)
  {
    pieces += findRoot(parent, static_cast<int>(c)) == static_cast<int>(c) ? 1 : 0;
  }
  if (pieces > 1)
  {
    // Cells that each have points of their own (a mesh written without merging them) fall
    // apart too: say so, and what merges them.
    std::set<std::pair<double, double>> positions;
    Eigen::Index repeated = 0;
    for (Eigen::Index v = 0; v < vertexCount; ++v)
    {
      repeated += positions.emplace(V(v, 0) + 0.0, V(v, 1) + 0.0).second ? 0 : 1;
    }
    std::ostringstream hint;
    if (repeated > 0)
    {
      hint << " (" << repeated << " of its points lie where other points are: cells that do not "
           << "share their points share no edge; merge them first, e.g. with vtkCleanPolyData or "
           << "ParaView's Clean filter, in both meshes alike)";
    }
    return failureOf("the mesh falls into ", pieces,
      " pieces that share no edge; a morph needs one edge-connected mesh", hint.str());
  }
  return Status::success();
}

/// +1 / -1 for a valid counter-clockwise / clockwise cell, 0 for degenerate or not convex.
int cellOrientation(const Points& V, const Cells& cells, Eigen::Index c, double areaScale)
{
  const double smallest = minCornerArea(V, cells, c);
  if (smallest > areaScale)
  {
    return 1;
  }
  // The corners of a clockwise cell all have negative cross products.
  Cells reversed = cells.row(c);
  std::reverse(reversed.data(), reversed.data() + cellSize(cells, c));
  return minCornerArea(V, reversed, 0) > areaScale ? -1 : 0;
}

Status checkShape(const Points& V, const Cells& cells, Eigen::Index c, int orientation,
  const char* name, double areaScale)
{
  if (orientation != 0)
  {
    return Status::success();
  }
  if (std::abs(signedCellArea(V, cells, c)) <= areaScale)
  {
    return failureOf(name, " cell ", c, " is degenerate (zero area)");
  }
  return failureOf(name, " cell ", c, " is not strictly convex (a quadrilateral must be)");
}
} // namespace

Status validateMeshPair(
  const Points& source, const Points& target, const Cells& cells, Cells& orientedCells)
{
  if (source.rows() != target.rows())
  {
    return failureOf("source has ", source.rows(), " points but target has ", target.rows());
  }
  // In order: each check relies on the ones before it (ids in range before connectivity).
  Status status = checkIds(cells, source.rows());
  status = status.ok ? checkFinite(source, "source") : status;
  status = status.ok ? checkFinite(target, "target") : status;
  status = status.ok ? checkConnected(cells, source) : status;
  if (!status.ok)
  {
    return status;
  }

  const double sourceScale = 1e-12 * std::pow(boundingBoxDiagonal(source), 2);
  const double targetScale = 1e-12 * std::pow(boundingBoxDiagonal(target), 2);
  int meshOrientation = 0;
  Eigen::Index reversed = 0, firstReversed = -1;
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    const int s = cellOrientation(source, cells, c, sourceScale);
    const int t = cellOrientation(target, cells, c, targetScale);
    for (const Status& check : { checkShape(source, cells, c, s, "source", sourceScale),
           checkShape(target, cells, c, t, "target", targetScale) })
    {
      if (!check.ok)
      {
        return check;
      }
    }
    if (meshOrientation == 0)
    {
      meshOrientation = s;
    }
    if (s != meshOrientation)
    {
      return failureOf("source cell ", c, " is oriented opposite to cell 0: the source mesh folds "
                                       "over itself or is not consistently ordered");
    }
    if (t != s)
    {
      firstReversed = firstReversed < 0 ? c : firstReversed;
      ++reversed;
    }
  }
  if (reversed == cells.rows())
  {
    return failureOf("every cell is reversed (mirrored) between source and target: the target is "
                     "a mirror image of the source (reflect it, e.g. negate one coordinate)");
  }
  if (reversed > 0)
  {
    return failureOf("cell ", firstReversed, " is reversed (mirrored) between source and target (",
      reversed, " of ", cells.rows(), " cells): the target folds over itself there");
  }
  orientedCells = cells;
  if (meshOrientation < 0)
  {
    for (Eigen::Index c = 0; c < cells.rows(); ++c)
    {
      std::reverse(orientedCells.row(c).data(), orientedCells.row(c).data() + cellSize(cells, c));
    }
  }
  return Status::success();
}
} // namespace strainmorph
