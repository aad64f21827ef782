#include "BlockCholesky.h"

#include "HelperThread.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <type_traits>
#include <utility>

namespace strainmorph
{
/// The factorization's working arrays as plain pointers: with the vectors behind references,
/// gcc reloads them in the inner loops (1.4 times slower). work: a block per block (x), fill:
/// each column's next position, L's columnStart, rows and values (as Scalar: float or double),
/// and the reciprocals of the diagonal of L's diagonal blocks (2 per block: multiplications in
/// place of divisions, whose latency held up the inner loops: the bent bar at 10k vertices with
/// 31 frames 10 % faster, at the paper's size 15 %).
template <typename Scalar>
struct FactorArrays
{
  Eigen::Matrix2d* work;
  int* fill;
  const int* columnStart;
  int* rows;
  Scalar* values;
  double* reciprocals;
};

namespace
{
using Block = Eigen::Map<Eigen::Matrix2d>;
using ConstBlock = Eigen::Map<const Eigen::Matrix2d>;

/// Block p of L (stored column-major), in double. (In single precision, Eigen's product of a
/// cast Map took the factorization 2.2 times as long as this copy.)
inline ConstBlock storedBlock(const double* values, int p)
{
  return ConstBlock(values + 4 * static_cast<size_t>(p));
}
inline Eigen::Matrix2d storedBlock(const float* values, int p)
{
  const float* l = values + 4 * static_cast<size_t>(p);
  Eigen::Matrix2d block;
  block << l[0], l[2], l[1], l[3];
  return block;
}

/// Stores block as block p of L, rounded to Scalar.
template <typename Scalar>
inline void storeBlock(Scalar* values, int p, const Eigen::Matrix2d& block)
{
  Eigen::Map<Eigen::Matrix<Scalar, 2, 2>>(values + 4 * static_cast<size_t>(p)) =
    block.template cast<Scalar>();
}

/// One block of row k of L in the up-looking factorization: y = L(k, j)^T from what is left of
/// x_j (work[j], zeroed after), subtract(row, L(row, j) y) for the blocks of column j above row
/// k, y^T y taken off d (the row's diagonal block), L(k, j) = y^T appended to column j, rounded
/// to Scalar (the later rows use it so rounded: in single precision, L is then the exact factor
/// of a matrix within single-precision rounding of A).
template <typename Scalar, class Subtract>
inline void eliminateBlock(
  int j, int k, const FactorArrays<Scalar>& a, Eigen::Matrix2d& d, Subtract subtract)
{
  const double below = a.values[4 * a.columnStart[j] + 1];
  Eigen::Matrix2d y;
  y.row(0) = a.work[j].row(0) * a.reciprocals[2 * j];
  y.row(1) = (a.work[j].row(1) - below * y.row(0)) * a.reciprocals[2 * j + 1];
  a.work[j].setZero();
  const int filled = a.fill[j];
  for (int p = a.columnStart[j] + 1; p < filled; ++p)
  {
    subtract(a.rows[p], storedBlock(a.values, p) * y);
  }
  d.noalias() -= y.transpose() * y;
  const int p = a.fill[j]++;
  a.rows[p] = k;
  storeBlock(a.values, p, y.transpose());
}

/// blockEntries' marks: no entry (a zero), and a one (the diagonal of a missing unknown).
constexpr int noEntry = -1;
constexpr int unitEntry = -2;

/// The shared blocks may cost at most this fraction of a solve.
constexpr double sharedLimit = 0.3;
/// Two threads are used when the larger part and the shared blocks cost at most this fraction
/// of a solve: a speed-up of 1.33 at best (solves are bound by memory bandwidth).
constexpr double largestParallelCost = 0.75;
} // namespace

BlockCholesky::BlockCholesky(
  std::vector<int> slots, HelperThread* helperThread, FactorPrecision factorPrecision)
  : slotOfUnknown(std::move(slots))
  , precision(factorPrecision)
  , availableHelper(helperThread)
{
  for (const int slot : slotOfUnknown)
  {
    blockCount = std::max(blockCount, slot / 2 + 1);
  }
  slotUsed.assign(2 * static_cast<size_t>(blockCount), 0);
  for (const int slot : slotOfUnknown)
  {
    slotUsed[slot] = 1;
  }
}

BlockCholesky::~BlockCholesky() = default;

std::vector<int> BlockCholesky::unknownParts() const
{
  std::vector<int> parts;
  if (helper)
  {
    parts.reserve(slotOfUnknown.size());
    for (const int slot : slotOfUnknown)
    {
      const int block = slot / 2;
      parts.push_back(block < partEnd[0] ? 0 : block < partEnd[1] ? 1 : 2);
    }
  }
  return parts;
}

void BlockCholesky::analyse(const Eigen::SparseMatrix<double>& lower)
{
  partEnd = { { blockCount, blockCount } };
  analysePattern(lower);
  if (availableHelper && blockCount >= twoThreadBlocks && renumberForTwoThreads())
  {
    analysePattern(lower);
    helper = availableHelper;
  }
}

bool BlockCholesky::renumberForTwoThreads()
{
  // A block's solve cost is its column's blocks; a subtree's, the sum over it.
  std::vector<double> cost(blockCount), subtreeCost(blockCount);
  std::vector<int> childStart(blockCount + 1, 0), children(blockCount);
  double total = 0.0;
  for (int j = 0; j < blockCount; ++j)
  {
    cost[j] = factorStart[j + 1] - factorStart[j];
    total += cost[j];
    if (parent[j] >= 0)
    {
      ++childStart[parent[j] + 1];
    }
  }
  for (int j = 0; j < blockCount; ++j)
  {
    childStart[j + 1] += childStart[j];
  }
  std::vector<int> filled(childStart.begin(), childStart.end() - 1);
  std::vector<int> candidates;
  for (int j = 0; j < blockCount; ++j)
  {
    subtreeCost[j] += cost[j];
    if (parent[j] >= 0)
    {
      subtreeCost[parent[j]] += subtreeCost[j]; // a parent comes after its children
      children[filled[parent[j]]++] = j;
    }
    else
    {
      candidates.push_back(j);
    }
  }
  // Whole subtrees go to the lighter part, heaviest first. Then the heaviest subtree's root is
  // shared and its children's subtrees taken instead, again and again: the split kept is the
  // one of least parallel cost (the larger part plus the shared blocks), as long as the shared
  // blocks stay within sharedLimit.
  std::vector<int> part(blockCount, 2);
  const auto assignParts = [&](std::vector<int>& roots, double partCost[2]) {
    std::sort(roots.begin(), roots.end(), [&](int a, int b) { return subtreeCost[a] > subtreeCost[b]; });
    partCost[0] = partCost[1] = 0.0;
    for (const int root : roots)
    {
      const int lighter = partCost[0] <= partCost[1] ? 0 : 1;
      part[root] = lighter;
      partCost[lighter] += subtreeCost[root];
    }
  };
  std::vector<int> bestCandidates;
  double shared = 0.0, bestCost = total;
  for (;;)
  {
    double partCost[2];
    assignParts(candidates, partCost);
    const double parallelCost = std::max(partCost[0], partCost[1]) + shared;
    if (parallelCost < bestCost)
    {
      bestCost = parallelCost;
      bestCandidates = candidates;
    }
    if (candidates.empty() || shared > sharedLimit * total)
    {
      break;
    }
    const int heaviest = candidates.front();
    shared += cost[heaviest];
    candidates.erase(candidates.begin());
    candidates.insert(candidates.end(), children.begin() + childStart[heaviest],
      children.begin() + childStart[heaviest + 1]);
  }
  if (bestCost > largestParallelCost * total)
  {
    return false;
  }
  // The blocks shared after the best split are back in its subtrees.
  std::fill(part.begin(), part.end(), 2);
  double partCost[2];
  assignParts(bestCandidates, partCost);
  // Every block below a part's root is in that part.
  for (int j = blockCount - 1; j >= 0; --j)
  {
    const bool root = parent[j] < 0 || part[parent[j]] == 2;
    part[j] = root ? part[j] : part[parent[j]];
  }
  std::vector<int> renumbered(blockCount);
  int next = 0;
  for (int p = 0; p < 3; ++p)
  {
    for (int j = 0; j < blockCount; ++j)
    {
      renumbered[j] = part[j] == p ? next++ : renumbered[j];
    }
    if (p < 2)
    {
      partEnd[p] = next;
    }
  }
  std::fill(slotUsed.begin(), slotUsed.end(), 0);
  for (int& slot : slotOfUnknown)
  {
    slot = 2 * renumbered[slot / 2] + slot % 2;
    slotUsed[slot] = 1;
  }
  return true; // balanced parts are both non-empty
}

void BlockCholesky::analysePattern(const Eigen::SparseMatrix<double>& lower)
{
  const int* outer = lower.outerIndexPtr();
  const int* inner = lower.innerIndexPtr();
  const int n = static_cast<int>(lower.cols());

  // The upper block triangle's pattern and where each entry of lower goes. The entries are
  // bucketed by the block column they go to (a counting sort: sorting all (column, row) pairs
  // had taken the analysis 7 ms at 10k vertices, about a factorization's time), then each
  // column's rows are collected once each, the diagonal included, and sorted.
  const auto columnOf = [&](int r, int c) {
    return std::max(slotOfUnknown[r] / 2, slotOfUnknown[c] / 2);
  };
  std::vector<int> bucketStart(blockCount + 2, 0);
  for (int c = 0; c < n; ++c)
  {
    for (int p = outer[c]; p < outer[c + 1]; ++p)
    {
      ++bucketStart[columnOf(inner[p], c) + 2];
    }
  }
  for (int k = 0; k < blockCount; ++k)
  {
    bucketStart[k + 2] += bucketStart[k + 1];
  }
  // Each entry p of lower with its column c, bucket by bucket.
  std::vector<std::pair<int, int>> bucketed(static_cast<size_t>(lower.nonZeros()));
  for (int c = 0; c < n; ++c)
  {
    for (int p = outer[c]; p < outer[c + 1]; ++p)
    {
      bucketed[bucketStart[columnOf(inner[p], c) + 1]++] = { p, c };
    }
  }
  matrixStart.assign(blockCount + 1, 0);
  matrixRow.clear();
  blockEntries.clear();
  matrixRow.reserve(static_cast<size_t>(blockCount) + lower.nonZeros() / 3);
  blockEntries.reserve(4 * matrixRow.capacity());
  entryCount = lower.nonZeros();
  // For the column at hand: the last column each block row was met in, and its position.
  std::vector<int> metIn(blockCount, -1), position(blockCount);
  for (int k = 0; k < blockCount; ++k)
  {
    const int first = static_cast<int>(matrixRow.size());
    metIn[k] = k;
    matrixRow.push_back(k);
    for (int e = bucketStart[k]; e < bucketStart[k + 1]; ++e)
    {
      const auto [p, c] = bucketed[e];
      const int row = std::min(slotOfUnknown[inner[p]] / 2, slotOfUnknown[c] / 2);
      if (metIn[row] != k)
      {
        metIn[row] = k;
        matrixRow.push_back(row);
      }
    }
    std::sort(matrixRow.begin() + first, matrixRow.end());
    for (int q = first; q < static_cast<int>(matrixRow.size()); ++q)
    {
      position[matrixRow[q]] = q;
    }
    matrixStart[k + 1] = static_cast<int>(matrixRow.size());
    blockEntries.resize(4 * matrixRow.size(), noEntry);
    // A(r, c) is entry (component of r, component of c) of block (block of r, block of c),
    // stored as its transpose when that block is below the diagonal; within a diagonal block
    // it is also A(c, r).
    for (int e = bucketStart[k]; e < bucketStart[k + 1]; ++e)
    {
      const auto [p, c] = bucketed[e];
      int rowSlot = slotOfUnknown[inner[p]], columnSlot = slotOfUnknown[c];
      if (rowSlot / 2 > columnSlot / 2)
      {
        std::swap(rowSlot, columnSlot);
      }
      const int block = 4 * position[rowSlot / 2];
      blockEntries[block + rowSlot % 2 + 2 * (columnSlot % 2)] = p;
      if (rowSlot / 2 == columnSlot / 2)
      {
        blockEntries[block + columnSlot % 2 + 2 * (rowSlot % 2)] = p;
      }
    }
    // A missing unknown's row and column are the identity's.
    for (int c = 0; c < 2; ++c)
    {
      if (!slotUsed[2 * k + c])
      {
        blockEntries[4 * position[k] + 3 * c] = unitEntry;
      }
    }
  }
  matrixRow.shrink_to_fit(); // reserved for more blocks than a mesh has
  blockEntries.shrink_to_fit();

  // The elimination tree (CSparse's cs_etree), with path-compressed ancestors.
  parent.assign(blockCount, -1);
  std::vector<int> ancestor(blockCount, -1);
  for (int k = 0; k < blockCount; ++k)
  {
    for (int p = matrixStart[k]; p < matrixStart[k + 1]; ++p)
    {
      for (int i = matrixRow[p]; i != -1 && i < k;)
      {
        const int next = ancestor[i];
        ancestor[i] = k;
        if (next == -1)
        {
          parent[i] = k;
        }
        i = next;
      }
    }
  }

  // Column counts of L from the row patterns; the diagonal block leads each column.
  marks.assign(blockCount, -1);
  std::vector<int> stack(blockCount);
  factorStart.assign(blockCount + 1, 0);
  std::vector<int> sharedRows(partEnd[1], 0);
  const int sharedStart = partEnd[1];
  sharedPatternStart.assign(1, 0);
  sharedPatternBlocks.clear();
  for (int k = 0; k < blockCount; ++k)
  {
    ++factorStart[k + 1];
    const size_t first = sharedPatternBlocks.size();
    for (int t = rowPattern(k, stack); t < blockCount; ++t)
    {
      ++factorStart[stack[t] + 1];
      if (k >= sharedStart)
      {
        if (stack[t] < sharedStart)
        {
          ++sharedRows[stack[t]];
        }
        else
        {
          sharedPatternBlocks.push_back(stack[t]);
        }
      }
    }
    if (k >= sharedStart)
    {
      std::sort(sharedPatternBlocks.begin() + first, sharedPatternBlocks.end());
      sharedPatternStart.push_back(static_cast<int>(sharedPatternBlocks.size()));
    }
  }
  for (int k = 0; k < blockCount; ++k)
  {
    factorStart[k + 1] += factorStart[k];
  }
  // A column's rows ascend, the shared ones last.
  firstSharedEntry.resize(partEnd[1]);
  for (int j = 0; j < partEnd[1]; ++j)
  {
    firstSharedEntry[j] = factorStart[j + 1] - sharedRows[j];
  }
  factorRow.resize(factorStart[blockCount]);
  const size_t factorSize = 4 * static_cast<size_t>(factorStart[blockCount]);
  singlePrecision = precision == FactorPrecision::Single ||
    (precision == FactorPrecision::Automatic && factorSize * sizeof(double) > singlePrecisionBytes);
  if (singlePrecision)
  {
    singleValues.resize(factorSize);
  }
  else
  {
    doubleValues.resize(factorSize);
  }
  pivotReciprocals.resize(2 * static_cast<size_t>(blockCount));
  const size_t sharedCount = static_cast<size_t>(blockCount - sharedStart);
  for (std::vector<double>& updates : sharedRowUpdates)
  {
    updates.assign(sharedStart < blockCount ? 4 * (sharedPatternBlocks.size() + sharedCount) : 0, 0.0);
  }
}

int BlockCholesky::rowPattern(int k, std::vector<int>& stack)
{
  // Row k of L is nonzero on the etree paths from the blocks of column k up to k (CSparse's
  // cs_ereach); each path is pushed whole, so that every block comes before its ancestors.
  int top = blockCount;
  marks[k] = k;
  for (int p = matrixStart[k]; p < matrixStart[k + 1]; ++p)
  {
    int length = 0;
    for (int i = matrixRow[p]; i != -1 && marks[i] != k; i = parent[i])
    {
      stack[length++] = i;
      marks[i] = k;
    }
    while (length > 0)
    {
      stack[--top] = stack[--length];
    }
  }
  return top;
}

template <typename Scalar>
void BlockCholesky::factorizeRows(int begin, int end, const double* values,
  std::vector<Eigen::Matrix2d>& x, std::vector<int>& next, Pivots& pivots)
{
  const FactorArrays<Scalar> a = arrays<Scalar>(x, next);
  Eigen::Matrix2d* const work = a.work;
  std::vector<int> stack(blockCount);
  for (int k = begin; k < end; ++k)
  {
    for (int p = matrixStart[k]; p < matrixStart[k + 1]; ++p)
    {
      work[matrixRow[p]] = matrixBlock(p, values);
    }
    Eigen::Matrix2d d = work[k];
    work[k].setZero();
    for (int t = rowPattern(k, stack); t < blockCount; ++t)
    {
      eliminateBlock(stack[t], k, a, d,
        [work](int row, const Eigen::Matrix2d& product) { work[row] -= product; });
    }
    if (!appendDiagonal(k, d, a, pivots))
    {
      return;
    }
  }
}

template <typename Scalar>
FactorArrays<Scalar> BlockCholesky::arrays(std::vector<Eigen::Matrix2d>& x, std::vector<int>& next)
{
  Scalar* values;
  if constexpr (std::is_same_v<Scalar, float>)
  {
    values = singleValues.data();
  }
  else
  {
    values = doubleValues.data();
  }
  return { x.data(), next.data(), factorStart.data(), factorRow.data(), values,
    pivotReciprocals.data() };
}

Eigen::Matrix2d BlockCholesky::matrixBlock(int p, const double* values) const
{
  Eigen::Matrix2d block;
  for (int i = 0; i < 4; ++i)
  {
    const int entry = blockEntries[4 * static_cast<size_t>(p) + i];
    block(i) = entry >= 0 ? values[entry] : entry == unitEntry ? 1.0 : 0.0;
  }
  return block;
}

template <typename Scalar>
bool BlockCholesky::appendDiagonal(
  int k, const Eigen::Matrix2d& d, const FactorArrays<Scalar>& a, Pivots& pivots) const
{
  // The 2 x 2 Cholesky factor of what is left of the diagonal block.
  const double first = d(0, 0);
  const double l00 = std::sqrt(first), l10 = d(1, 0) / l00;
  const double second = d(1, 1) - l10 * l10;
  if (!(first > 0.0 && second > 0.0))
  {
    pivots.positive = false;
    return false;
  }
  for (int c = 0; c < 2; ++c)
  {
    if (slotUsed[2 * k + c])
    {
      pivots.smallest = std::min(pivots.smallest, c == 0 ? first : second);
      pivots.largest = std::max(pivots.largest, c == 0 ? first : second);
    }
  }
  const double l11 = std::sqrt(second);
  const int p = a.fill[k]++;
  a.rows[p] = k;
  Eigen::Matrix2d factor;
  factor << l00, 0.0, l10, l11;
  storeBlock(a.values, p, factor);
  a.reciprocals[2 * k] = 1.0 / l00;
  a.reciprocals[2 * k + 1] = 1.0 / l11;
  return true;
}

template <typename Scalar>
void BlockCholesky::factorizeSharedRowsInPart(
  int part, const double* values, std::vector<Eigen::Matrix2d>& x, std::vector<int>& next)
{
  const int begin = part == 0 ? 0 : partEnd[0], end = partEnd[part];
  const int sharedStart = partEnd[1];
  const FactorArrays<Scalar> a = arrays<Scalar>(x, next);
  Eigen::Matrix2d* const work = a.work;
  // Updates of the shared blocks of the row, then stored by its shared pattern (diagonal
  // block first).
  std::vector<Eigen::Matrix2d> shared(static_cast<size_t>(blockCount - sharedStart), Eigen::Matrix2d::Zero());
  Eigen::Matrix2d* const sharedWork = shared.data();
  double* updates = sharedRowUpdates[part].data();
  std::vector<int> stack(blockCount);
  for (int k = sharedStart; k < blockCount; ++k)
  {
    // The row's pattern in this part: the etree paths from the part's blocks of column k, up
    // to the part's roots.
    int top = blockCount;
    for (int p = matrixStart[k]; p < matrixStart[k + 1]; ++p)
    {
      const int row = matrixRow[p];
      if (row < begin || row >= end)
      {
        continue;
      }
      work[row] = matrixBlock(p, values);
      int length = 0;
      for (int i = row; i >= begin && i < end && marks[i] != k; i = parent[i])
      {
        stack[length++] = i;
        marks[i] = k;
      }
      while (length > 0)
      {
        stack[--top] = stack[--length];
      }
    }
    Eigen::Matrix2d d = Eigen::Matrix2d::Zero();
    for (int t = top; t < blockCount; ++t)
    {
      eliminateBlock(stack[t], k, a, d,
        [work, sharedWork, sharedStart](int row, const Eigen::Matrix2d& product) {
          (row < sharedStart ? work[row] : sharedWork[row - sharedStart]) -= product;
        });
    }
    Block{ updates } = d;
    updates += 4;
    for (int q = sharedPatternStart[k - sharedStart]; q < sharedPatternStart[k - sharedStart + 1]; ++q)
    {
      Eigen::Matrix2d& update = sharedWork[sharedPatternBlocks[q] - sharedStart];
      Block{ updates } = update;
      updates += 4;
      update.setZero();
    }
  }
}

template <typename Scalar>
void BlockCholesky::factorizeSharedRows(
  const double* values, std::vector<Eigen::Matrix2d>& x, std::vector<int>& next, Pivots& pivots)
{
  const int sharedStart = partEnd[1];
  const FactorArrays<Scalar> a = arrays<Scalar>(x, next);
  Eigen::Matrix2d* const work = a.work;
  const double* updates[2] = { sharedRowUpdates[0].data(), sharedRowUpdates[1].data() };
  for (int k = sharedStart; k < blockCount; ++k)
  {
    for (int p = matrixStart[k]; p < matrixStart[k + 1]; ++p)
    {
      if (matrixRow[p] >= sharedStart)
      {
        work[matrixRow[p]] = matrixBlock(p, values);
      }
    }
    // What the parts' columns took off the row (factorizeSharedRowsInPart).
    Eigen::Matrix2d d = work[k] + ConstBlock(updates[0]) + ConstBlock(updates[1]);
    work[k].setZero();
    updates[0] += 4;
    updates[1] += 4;
    const int first = sharedPatternStart[k - sharedStart], last = sharedPatternStart[k - sharedStart + 1];
    for (int q = first; q < last; ++q)
    {
      work[sharedPatternBlocks[q]] += ConstBlock(updates[0]) + ConstBlock(updates[1]);
      updates[0] += 4;
      updates[1] += 4;
    }
    // The shared blocks of the pattern, ascending: a topological order.
    for (int q = first; q < last; ++q)
    {
      eliminateBlock(sharedPatternBlocks[q], k, a, d,
        [work](int row, const Eigen::Matrix2d& product) { work[row] -= product; });
    }
    if (!appendDiagonal(k, d, a, pivots))
    {
      return;
    }
  }
}

bool BlockCholesky::factorize(const Eigen::SparseMatrix<double>& lower, double smallestPivotRatio)
{
  if (!lower.isCompressed() || lower.cols() != static_cast<Eigen::Index>(slotOfUnknown.size()) ||
    (!factorStart.empty() && lower.nonZeros() != entryCount))
  {
    return false; // not the matrix, or not the pattern, this factorization is for
  }
  if (factorStart.empty())
  {
    analyse(lower);
  }
  roundedToSingle = false; // L is written anew
  return singlePrecision ? factorizeWith<float>(lower.valuePtr(), smallestPivotRatio)
                         : factorizeWith<double>(lower.valuePtr(), smallestPivotRatio);
}

template <typename Scalar>
bool BlockCholesky::factorizeWith(const double* values, double smallestPivotRatio)
{
  // Up-looking: row k of L solves L(0:k, 0:k) Y = A(0:k, k) over its pattern, Y = L(k, 0:k)^T.
  // Row k reads and writes only blocks below k in the elimination tree, so each part's rows
  // touch that part's blocks only (x, next, marks and L's columns are shared, their entries
  // not).
  std::vector<Eigen::Matrix2d> x(blockCount, Eigen::Matrix2d::Zero());
  std::vector<int> next(factorStart.begin(), factorStart.end() - 1);
  std::fill(marks.begin(), marks.end(), -1);
  Pivots parts[2], shared;
  if (helper)
  {
    // Each part's rows, then its columns' share of the shared rows; the rest of those after.
    // Each thread keeps its pivots locally: parts[0] and parts[1] share a cache line, which
    // writing for every row would bounce between the threads.
    const auto factorizePart = [&](int part) {
      Pivots pivots;
      factorizeRows<Scalar>(part == 0 ? 0 : partEnd[0], partEnd[part], values, x, next, pivots);
      if (pivots.positive)
      {
        factorizeSharedRowsInPart<Scalar>(part, values, x, next);
      }
      parts[part] = pivots;
    };
    helper->runBoth([&] { factorizePart(0); }, [&] { factorizePart(1); });
    if (parts[0].positive && parts[1].positive)
    {
      factorizeSharedRows<Scalar>(values, x, next, shared);
    }
  }
  else
  {
    factorizeRows<Scalar>(0, blockCount, values, x, next, parts[0]);
  }
  if (!parts[0].positive || !parts[1].positive)
  {
    return false;
  }
  const double smallest = std::min({ parts[0].smallest, parts[1].smallest, shared.smallest });
  const double largest = std::max({ parts[0].largest, parts[1].largest, shared.largest });
  return shared.positive && (blockCount == 0 || smallest > smallestPivotRatio * largest);
}

void BlockCholesky::roundToSingle(int firstColumn, int endColumn)
{
  // In chunks, each read whole before its floats are written: chunk c's floats take the bytes
  // of the first half of its doubles' (c = 0) or of chunks read before (memcpy, since the
  // bytes change type).
  constexpr size_t chunk = 64;
  unsigned char* const bytes = reinterpret_cast<unsigned char*>(
    doubleValues.data() + 4 * static_cast<size_t>(factorStart[firstColumn]));
  const size_t count = 4 * static_cast<size_t>(factorStart[endColumn] - factorStart[firstColumn]);
  double read[chunk];
  float rounded[chunk];
  for (size_t begin = 0; begin < count; begin += chunk)
  {
    const size_t length = std::min(chunk, count - begin);
    std::memcpy(read, bytes + begin * sizeof(double), length * sizeof(double));
    std::copy(read, read + length, rounded);
    std::memcpy(bytes + begin * sizeof(float), rounded, length * sizeof(float));
  }
}

Eigen::VectorXd BlockCholesky::solve(const Eigen::VectorXd& rhs) const
{
  return solvesInSinglePrecision() ? solveWith<float>(rhs) : solveWith<double>(rhs);
}

Eigen::VectorXd BlockCholesky::solveApproximately(const Eigen::VectorXd& rhs)
{
  if (!solvesInSinglePrecision())
  {
    if (helper)
    {
      helper->runBoth([this] { roundToSingle(0, partEnd[0]); },
        [this] { roundToSingle(partEnd[0], partEnd[1]); });
    }
    else
    {
      roundToSingle(0, partEnd[1]);
    }
    roundToSingle(partEnd[1], blockCount);
    roundedToSingle = true;
  }
  return solveWith<float>(rhs);
}

namespace
{
/// The blocks of a range of L's columns as stored (in single precision, or in double), or as
/// roundToSingle leaves them: packed as Scalar from the bytes of the range's first block.
template <typename Scalar>
struct StoredBlocks
{
  const unsigned char* bytes;
  int first;

  /// Block p as an expression in double (a Map nests by value: nothing dangles). Returning a
  /// Matrix2d instead made the solves a sixth slower.
  auto operator()(int p) const
  {
    return Eigen::Map<const Eigen::Matrix<Scalar, 2, 2>>(
      reinterpret_cast<const Scalar*>(bytes) + 4 * static_cast<size_t>(p - first))
      .template cast<double>();
  }
};
} // namespace

template <typename Scalar>
Eigen::VectorXd BlockCholesky::solveWith(const Eigen::VectorXd& rhs) const
{
  const auto blocksFrom = [this](int column) {
    const size_t first = 4 * static_cast<size_t>(factorStart[column]);
    const void* bytes = singlePrecision ? static_cast<const void*>(singleValues.data() + first)
                                        : static_cast<const void*>(doubleValues.data() + first);
    return StoredBlocks<Scalar>{ static_cast<const unsigned char*>(bytes), factorStart[column] };
  };
  Eigen::VectorXd y = Eigen::VectorXd::Zero(2 * blockCount);
  for (size_t i = 0; i < slotOfUnknown.size(); ++i)
  {
    y(slotOfUnknown[i]) = rhs(static_cast<Eigen::Index>(i));
  }
  // L z = y, then L^T x = z, block by block. Forwards, a part's columns update the shared
  // rows in an array of the part's own (sharedUpdates, added after both parts are done).
  // Plain pointers, as in factorizeRows.
  const int sharedStart = partEnd[1];
  double* const solution = y.data();
  const int* const columnStart = factorStart.data();
  const int* const rows = factorRow.data();
  const int* const firstShared = firstSharedEntry.data();
  const double* const reciprocal = pivotReciprocals.data();
  const auto forwards = [=](int begin, int end, double* sharedUpdates) {
    const StoredBlocks<Scalar> block = blocksFrom(begin);
    for (int j = begin; j < end; ++j)
    {
      const double below = block(columnStart[j]).coeff(1, 0);
      double* const z = solution + 2 * j;
      z[0] *= reciprocal[2 * j];
      z[1] = (z[1] - below * z[0]) * reciprocal[2 * j + 1];
      const Eigen::Vector2d zj(z[0], z[1]);
      const int own = sharedUpdates ? firstShared[j] : columnStart[j + 1];
      for (int p = columnStart[j] + 1; p < own; ++p)
      {
        Eigen::Map<Eigen::Vector2d>(solution + 2 * rows[p]).noalias() -= block(p) * zj;
      }
      for (int p = own; p < columnStart[j + 1]; ++p)
      {
        Eigen::Map<Eigen::Vector2d>(sharedUpdates + 2 * (rows[p] - sharedStart)).noalias() -=
          block(p) * zj;
      }
    }
  };
  const auto backwards = [=](int begin, int end) {
    const StoredBlocks<Scalar> block = blocksFrom(begin);
    for (int j = end - 1; j >= begin; --j)
    {
      Eigen::Vector2d t(solution[2 * j], solution[2 * j + 1]);
      for (int p = columnStart[j] + 1; p < columnStart[j + 1]; ++p)
      {
        t.noalias() -=
          block(p).transpose() * Eigen::Map<const Eigen::Vector2d>(solution + 2 * rows[p]);
      }
      const double below = block(columnStart[j]).coeff(1, 0);
      solution[2 * j + 1] = t(1) * reciprocal[2 * j + 1];
      solution[2 * j] = (t(0) - below * solution[2 * j + 1]) * reciprocal[2 * j];
    }
  };
  if (helper)
  {
    const Eigen::Index sharedSize = 2 * (blockCount - sharedStart);
    Eigen::VectorXd sharedUpdates = Eigen::VectorXd::Zero(2 * sharedSize);
    helper->runBoth([&] { forwards(0, partEnd[0], sharedUpdates.data()); },
      [&] { forwards(partEnd[0], partEnd[1], sharedUpdates.data() + sharedSize); });
    y.tail(sharedSize) += sharedUpdates.head(sharedSize) + sharedUpdates.tail(sharedSize);
    forwards(sharedStart, blockCount, nullptr);
    backwards(sharedStart, blockCount);
    helper->runBoth(
      [&] { backwards(0, partEnd[0]); }, [&] { backwards(partEnd[0], partEnd[1]); });
  }
  else
  {
    forwards(0, blockCount, nullptr);
    backwards(0, blockCount);
  }
  Eigen::VectorXd x(static_cast<Eigen::Index>(slotOfUnknown.size()));
  for (size_t i = 0; i < slotOfUnknown.size(); ++i)
  {
    x(static_cast<Eigen::Index>(i)) = y(slotOfUnknown[i]);
  }
  return x;
}
} // namespace strainmorph
