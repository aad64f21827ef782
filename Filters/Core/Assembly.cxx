#include "Assembly.h"

#include <algorithm>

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
