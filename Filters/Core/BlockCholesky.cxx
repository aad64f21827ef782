#include "BlockCholesky.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace strainmorph
{
namespace
{
using Block = Eigen::Map<Eigen::Matrix2d>;
using ConstBlock = Eigen::Map<const Eigen::Matrix2d>;
} // namespace

BlockCholesky::BlockCholesky(std::vector<int> slots)
  : slotOfUnknown(std::move(slots))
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

void BlockCholesky::analyse(const Eigen::SparseMatrix<double>& lower)
{
  const int* outer = lower.outerIndexPtr();
  const int* inner = lower.innerIndexPtr();
  const int n = static_cast<int>(lower.cols());

  // The upper block triangle's pattern: (column, row) pairs, every diagonal block included.
  std::vector<std::pair<int, int>> blocks;
  blocks.reserve(static_cast<size_t>(lower.nonZeros() + blockCount));
  for (int b = 0; b < blockCount; ++b)
  {
    blocks.emplace_back(b, b);
  }
  for (int c = 0; c < n; ++c)
  {
    for (int p = outer[c]; p < outer[c + 1]; ++p)
    {
      const int bi = slotOfUnknown[inner[p]] / 2, bj = slotOfUnknown[c] / 2;
      blocks.emplace_back(std::max(bi, bj), std::min(bi, bj));
    }
  }
  std::sort(blocks.begin(), blocks.end());
  blocks.erase(std::unique(blocks.begin(), blocks.end()), blocks.end());
  matrixStart.assign(blockCount + 1, 0);
  matrixRow.resize(blocks.size());
  for (size_t q = 0; q < blocks.size(); ++q)
  {
    ++matrixStart[blocks[q].first + 1];
    matrixRow[q] = blocks[q].second;
  }
  for (int k = 0; k < blockCount; ++k)
  {
    matrixStart[k + 1] += matrixStart[k];
  }
  matrixValues.resize(4 * blocks.size());

  // Where each entry of lower goes: A(r, c) is entry (component of r, component of c) of
  // block (block of r, block of c), stored as its transpose when that block is below the
  // diagonal.
  entryTarget.resize(lower.nonZeros());
  entryMirror.resize(lower.nonZeros());
  for (int c = 0; c < n; ++c)
  {
    for (int p = outer[c]; p < outer[c + 1]; ++p)
    {
      const int r = inner[p];
      int rowSlot = slotOfUnknown[r], columnSlot = slotOfUnknown[c];
      if (rowSlot / 2 > columnSlot / 2)
      {
        std::swap(rowSlot, columnSlot);
      }
      const int row = rowSlot / 2, column = columnSlot / 2;
      const auto columnRows = matrixRow.begin();
      const int q = static_cast<int>(std::lower_bound(columnRows + matrixStart[column],
                                       columnRows + matrixStart[column + 1], row) -
        columnRows);
      entryTarget[p] = 4 * q + rowSlot % 2 + 2 * (columnSlot % 2);
      entryMirror[p] =
        row == column && r != c ? 4 * q + columnSlot % 2 + 2 * (rowSlot % 2) : -1;
    }
  }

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
  for (int k = 0; k < blockCount; ++k)
  {
    ++factorStart[k + 1];
    for (int t = rowPattern(k, stack); t < blockCount; ++t)
    {
      ++factorStart[stack[t] + 1];
    }
  }
  for (int k = 0; k < blockCount; ++k)
  {
    factorStart[k + 1] += factorStart[k];
  }
  factorRow.resize(factorStart[blockCount]);
  factorValues.resize(4 * static_cast<size_t>(factorStart[blockCount]));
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

bool BlockCholesky::factorize(const Eigen::SparseMatrix<double>& lower, double smallestPivotRatio)
{
  if (!lower.isCompressed() || lower.cols() != static_cast<Eigen::Index>(slotOfUnknown.size()) ||
    (!factorStart.empty() && static_cast<size_t>(lower.nonZeros()) != entryTarget.size()))
  {
    return false; // not the matrix, or not the pattern, this factorization is for
  }
  if (factorStart.empty())
  {
    analyse(lower);
  }
  std::fill(matrixValues.begin(), matrixValues.end(), 0.0);
  const double* values = lower.valuePtr();
  for (size_t e = 0; e < entryTarget.size(); ++e)
  {
    matrixValues[entryTarget[e]] = values[e];
    if (entryMirror[e] >= 0)
    {
      matrixValues[entryMirror[e]] = values[e];
    }
  }
  for (int b = 0; b < blockCount; ++b)
  {
    // The diagonal block is last in its column; a missing unknown gets an identity row.
    double* diagonal = matrixValues.data() + 4 * (matrixStart[b + 1] - 1);
    for (int c = 0; c < 2; ++c)
    {
      diagonal[3 * c] = slotUsed[2 * b + c] ? diagonal[3 * c] : 1.0;
    }
  }

  // Up-looking: row k of L solves L(0:k, 0:k) Y = A(0:k, k) over its pattern, Y = L(k, 0:k)^T.
  std::vector<Eigen::Matrix2d> x(blockCount, Eigen::Matrix2d::Zero());
  std::vector<int> next(factorStart.begin(), factorStart.end() - 1);
  std::vector<int> stack(blockCount);
  std::fill(marks.begin(), marks.end(), -1);
  double smallest = std::numeric_limits<double>::infinity(), largest = 0.0;
  for (int k = 0; k < blockCount; ++k)
  {
    for (int p = matrixStart[k]; p < matrixStart[k + 1]; ++p)
    {
      x[matrixRow[p]] = ConstBlock(matrixValues.data() + 4 * p);
    }
    Eigen::Matrix2d d = x[k];
    x[k].setZero();
    for (int t = rowPattern(k, stack); t < blockCount; ++t)
    {
      const int j = stack[t];
      const ConstBlock diagonal(factorValues.data() + 4 * factorStart[j]);
      Eigen::Matrix2d y;
      y.row(0) = x[j].row(0) / diagonal(0, 0);
      y.row(1) = (x[j].row(1) - diagonal(1, 0) * y.row(0)) / diagonal(1, 1);
      x[j].setZero();
      for (int p = factorStart[j] + 1; p < next[j]; ++p)
      {
        x[factorRow[p]].noalias() -= ConstBlock(factorValues.data() + 4 * p) * y;
      }
      d.noalias() -= y.transpose() * y;
      const int p = next[j]++;
      factorRow[p] = k;
      Block(factorValues.data() + 4 * p) = y.transpose();
    }
    // The 2 x 2 Cholesky factor of what is left of the diagonal block.
    const double first = d(0, 0);
    if (!(first > 0.0))
    {
      return false;
    }
    const double l00 = std::sqrt(first), l10 = d(1, 0) / l00;
    const double second = d(1, 1) - l10 * l10;
    if (!(second > 0.0))
    {
      return false;
    }
    for (int c = 0; c < 2; ++c)
    {
      if (slotUsed[2 * k + c])
      {
        smallest = std::min(smallest, c == 0 ? first : second);
        largest = std::max(largest, c == 0 ? first : second);
      }
    }
    const int p = next[k]++;
    factorRow[p] = k;
    Block(factorValues.data() + 4 * p) << l00, 0.0, l10, std::sqrt(second);
  }
  return blockCount == 0 || smallest > smallestPivotRatio * largest;
}

Eigen::VectorXd BlockCholesky::solve(const Eigen::VectorXd& rhs) const
{
  Eigen::VectorXd y = Eigen::VectorXd::Zero(2 * blockCount);
  for (size_t i = 0; i < slotOfUnknown.size(); ++i)
  {
    y(slotOfUnknown[i]) = rhs(static_cast<Eigen::Index>(i));
  }
  // L z = y, then L^T x = z, block by block.
  for (int j = 0; j < blockCount; ++j)
  {
    const ConstBlock diagonal(factorValues.data() + 4 * factorStart[j]);
    auto z = y.segment<2>(2 * j);
    z(0) /= diagonal(0, 0);
    z(1) = (z(1) - diagonal(1, 0) * z(0)) / diagonal(1, 1);
    for (int p = factorStart[j] + 1; p < factorStart[j + 1]; ++p)
    {
      y.segment<2>(2 * factorRow[p]).noalias() -= ConstBlock(factorValues.data() + 4 * p) * z;
    }
  }
  for (int j = blockCount - 1; j >= 0; --j)
  {
    Eigen::Vector2d t = y.segment<2>(2 * j);
    for (int p = factorStart[j] + 1; p < factorStart[j + 1]; ++p)
    {
      t.noalias() -=
        ConstBlock(factorValues.data() + 4 * p).transpose() * y.segment<2>(2 * factorRow[p]);
    }
    const ConstBlock diagonal(factorValues.data() + 4 * factorStart[j]);
    y(2 * j + 1) = t(1) / diagonal(1, 1);
    y(2 * j) = (t(0) - diagonal(1, 0) * y(2 * j + 1)) / diagonal(0, 0);
  }
  Eigen::VectorXd x(static_cast<Eigen::Index>(slotOfUnknown.size()));
  for (size_t i = 0; i < slotOfUnknown.size(); ++i)
  {
    x(static_cast<Eigen::Index>(i)) = y(slotOfUnknown[i]);
  }
  return x;
}
} // namespace strainmorph
