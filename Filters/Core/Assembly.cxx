#include "Assembly.h"

#include <algorithm>
#include <cstddef>
#include <utility>

namespace strainmorph
{
DofMap makeDofMap(Eigen::Index vertexCount, const std::vector<int>& fixedDofs)
{
  DofMap dofs;
  dofs.reduced.assign(static_cast<size_t>(2 * vertexCount), 0);
  for (const int d : fixedDofs)
  {
    dofs.reduced[d] = -1;
  }
  for (int& r : dofs.reduced)
  {
    r = r < 0 ? -1 : dofs.freeCount++;
  }
  return dofs;
}

std::vector<int> pairedSlots(const DofMap& dofs)
{
  // (first free dof, vertex) of every vertex with a free dof, in the order of the former.
  std::vector<std::pair<int, int>> vertices;
  const int vertexCount = static_cast<int>(dofs.reduced.size() / 2);
  for (int v = 0; v < vertexCount; ++v)
  {
    const int x = dofs.reduced[2 * v], y = dofs.reduced[2 * v + 1];
    if (x >= 0 || y >= 0)
    {
      vertices.emplace_back(x < 0 ? y : (y < 0 ? x : std::min(x, y)), v);
    }
  }
  std::sort(vertices.begin(), vertices.end());
  std::vector<int> slots(static_cast<size_t>(dofs.freeCount));
  for (size_t b = 0; b < vertices.size(); ++b)
  {
    for (int axis = 0; axis < 2; ++axis)
    {
      const int dof = dofs.reduced[2 * vertices[b].second + axis];
      if (dof >= 0)
      {
        slots[dof] = static_cast<int>(2 * b) + axis;
      }
    }
  }
  return slots;
}

TangentPattern analyseTangentPattern(const Cells& cells, const DofMap& dofs)
{
  // Column by column, free dofs ascending: the column's rows are the free dofs, from its own
  // down, of the vertices that share a cell with its vertex, each once; then each cell of that
  // vertex gets the slots of its element entries in the column. (With triplets of every element
  // entry summed by Eigen and each slot found by a binary search, this took 13-14 ms at 10k
  // vertices and 140 ms at 100k, and the triplets' 16 bytes per element entry were the peak of
  // the setup.)
  TangentPattern pattern;
  const int vertexCount = static_cast<int>(dofs.reduced.size() / 2);
  std::vector<int> cellStart(static_cast<size_t>(vertexCount) + 1, 0);
  pattern.firstSlot.assign(static_cast<size_t>(cells.rows()) + 1, 0);
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    const int n = cellSize(cells, c);
    for (int j = 0; j < n; ++j)
    {
      ++cellStart[cells(c, j) + 1];
    }
    pattern.firstSlot[c + 1] = pattern.firstSlot[c] + n * (2 * n + 1);
  }
  for (int v = 0; v < vertexCount; ++v)
  {
    cellStart[v + 1] += cellStart[v];
  }
  // The cells of each vertex, as (cell, the vertex's corner in it).
  std::vector<std::pair<int, int>> cellsOfVertex(cellStart.back());
  {
    std::vector<int> next(cellStart.begin(), cellStart.end() - 1);
    for (Eigen::Index c = 0; c < cells.rows(); ++c)
    {
      for (int j = 0; j < cellSize(cells, c); ++j)
      {
        cellsOfVertex[next[cells(c, j)]++] = { static_cast<int>(c), j };
      }
    }
  }
  std::vector<int> unknownOfDof(static_cast<size_t>(dofs.freeCount));
  for (size_t d = 0; d < dofs.reduced.size(); ++d)
  {
    if (dofs.reduced[d] >= 0)
    {
      unknownOfDof[dofs.reduced[d]] = static_cast<int>(d); // 2 vertex + axis
    }
  }
  pattern.slots.assign(static_cast<size_t>(pattern.firstSlot.back()), -1);
  std::vector<int> columnStart(static_cast<size_t>(dofs.freeCount) + 1, 0);
  std::vector<int> rows;
  // For the column at hand: the last column each vertex was met in, and each row's entry.
  std::vector<int> metIn(static_cast<size_t>(vertexCount), -1);
  std::vector<int> entryOfRow(static_cast<size_t>(dofs.freeCount));
  for (int column = 0; column < dofs.freeCount; ++column)
  {
    const int v = unknownOfDof[column] / 2, axis = unknownOfDof[column] % 2;
    const size_t first = rows.size();
    for (int k = cellStart[v]; k < cellStart[v + 1]; ++k)
    {
      const int c = cellsOfVertex[k].first;
      for (int j = 0; j < cellSize(cells, c); ++j)
      {
        const int u = cells(c, j);
        if (metIn[u] == column)
        {
          continue;
        }
        metIn[u] = column;
        for (int uAxis = 0; uAxis < 2; ++uAxis)
        {
          const int row = dofs.reduced[2 * u + uAxis];
          if (row >= column)
          {
            rows.push_back(row);
          }
        }
      }
    }
    std::sort(rows.begin() + static_cast<std::ptrdiff_t>(first), rows.end());
    columnStart[column + 1] = static_cast<int>(rows.size());
    for (size_t q = first; q < rows.size(); ++q)
    {
      entryOfRow[rows[q]] = static_cast<int>(q);
    }
    // Element entry (a, b), b <= a, is slot a (a + 1) / 2 + b of its cell; this column's are
    // those of the column's element dof a0 with the element dofs b whose dof is not smaller.
    for (int k = cellStart[v]; k < cellStart[v + 1]; ++k)
    {
      const auto [c, j] = cellsOfVertex[k];
      const int a0 = 2 * j + axis;
      for (int b = 0; b < 2 * cellSize(cells, c); ++b)
      {
        const int row = dofs.reduced[2 * cells(c, b / 2) + b % 2];
        if (row >= column)
        {
          const int a = std::max(a0, b), low = std::min(a0, b);
          pattern.slots[pattern.firstSlot[c] + a * (a + 1) / 2 + low] = entryOfRow[row];
        }
      }
    }
  }
  const std::vector<double> zeros(rows.size(), 0.0);
  pattern.matrix = Eigen::Map<const Eigen::SparseMatrix<double>>(dofs.freeCount, dofs.freeCount,
    static_cast<Eigen::Index>(rows.size()), columnStart.data(), rows.data(), zeros.data());
  return pattern;
}
} // namespace strainmorph
