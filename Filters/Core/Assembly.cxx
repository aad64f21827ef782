#include "Assembly.h"

#include <algorithm>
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
  TangentPattern pattern;
  auto elementDofs = [&](Eigen::Index c, int n, int* out) {
    for (int j = 0; j < n; ++j)
    {
      out[2 * j] = dofs.reduced[2 * cells(c, j)];
      out[2 * j + 1] = dofs.reduced[2 * cells(c, j) + 1];
    }
  };

  // The triplets (16 bytes per entry) are the peak of the setup: freed before the slots grow.
  size_t slotCount = 0;
  {
    std::vector<Eigen::Triplet<double>> triplets;
    size_t lowerCount = 0;
    for (Eigen::Index c = 0; c < cells.rows(); ++c)
    {
      const size_t n = static_cast<size_t>(cellSize(cells, c));
      lowerCount += n * (2 * n + 1);
      slotCount += n * (2 * n + 1);
    }
    triplets.reserve(lowerCount);
    int dofIds[8];
    for (Eigen::Index c = 0; c < cells.rows(); ++c)
    {
      const int n = cellSize(cells, c);
      elementDofs(c, n, dofIds);
      for (int a = 0; a < 2 * n; ++a)
      {
        for (int b = 0; b < 2 * n; ++b)
        {
          if (dofIds[a] >= 0 && dofIds[b] >= 0 && dofIds[a] >= dofIds[b])
          {
            triplets.emplace_back(dofIds[a], dofIds[b], 0.0);
          }
        }
      }
    }
    pattern.matrix.resize(dofs.freeCount, dofs.freeCount);
    pattern.matrix.setFromTriplets(triplets.begin(), triplets.end());
    pattern.matrix.makeCompressed();
  }

  const int* outer = pattern.matrix.outerIndexPtr();
  const int* inner = pattern.matrix.innerIndexPtr();
  pattern.firstSlot.reserve(cells.rows() + 1);
  pattern.slots.reserve(slotCount);
  int dofIds[8];
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    pattern.firstSlot.push_back(static_cast<int>(pattern.slots.size()));
    const int n = cellSize(cells, c);
    elementDofs(c, n, dofIds);
    for (int a = 0; a < 2 * n; ++a)
    {
      for (int b = 0; b <= a; ++b)
      {
        const int row = std::max(dofIds[a], dofIds[b]);
        const int col = std::min(dofIds[a], dofIds[b]);
        if (col < 0)
        {
          pattern.slots.push_back(-1);
          continue;
        }
        const int* found = std::lower_bound(inner + outer[col], inner + outer[col + 1], row);
        pattern.slots.push_back(static_cast<int>(found - inner));
      }
    }
  }
  pattern.firstSlot.push_back(static_cast<int>(pattern.slots.size()));
  return pattern;
}
} // namespace strainmorph
