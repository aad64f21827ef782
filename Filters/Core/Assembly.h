/**
 * @file Assembly.h
 * @brief Degrees of freedom and the fixed sparsity pattern of the tangent matrix.
 *
 * The pattern is analysed once per mesh; every later assembly only adds element values into
 * precomputed slots of the compressed matrix.
 */
#ifndef strainmorph_Assembly_h
#define strainmorph_Assembly_h

#include "Mesh.h"

#include <Eigen/SparseCore>

#include <vector>

namespace strainmorph
{
/// Numbering of the free degrees of freedom (x and y of every vertex, less the fixed ones).
struct DofMap
{
  /// Size 2 #V: for dof 2v + axis, its index among the free dofs, or -1 when fixed.
  std::vector<int> reduced;
  /// Number of free dofs.
  int freeCount = 0;
};

/// Numbers the 2 vertexCount dofs, leaving out fixedDofs (indices 2v + axis).
DofMap makeDofMap(Eigen::Index vertexCount, const std::vector<int>& fixedDofs);

/// The free dofs as pairs, for a factorization in 2 x 2 blocks (BlockCholesky): entry d is
/// 2 b + axis for free dof d, of the b-th vertex with a free dof, the vertices taken in the
/// order of their first free dof. Size dofs.freeCount.
std::vector<int> pairedSlots(const DofMap& dofs);

/// Lower triangle of the reduced tangent matrix with, for each cell, the slot of each element
/// matrix entry in its value array.
struct TangentPattern
{
  /// #free by #free, lower triangle, compressed; values are overwritten by each assembly.
  Eigen::SparseMatrix<double> matrix;
  /// Offsets into slots: cell c owns slots[firstSlot[c] .. firstSlot[c + 1]). Size #C + 1.
  std::vector<int> firstSlot;
  /// For each cell with n vertices, the n (2n + 1) element matrix entries (a, b) with b <= a,
  /// row by row: the index into matrix.valuePtr() of the lower-triangle entry they add to (the
  /// tangent is symmetric, so (a, b) and (b, a) go to one entry), or -1 for a fixed dof.
  std::vector<int> slots;
};

/// Analyses the pattern of the tangent of cells over dofs.
TangentPattern analyseTangentPattern(const Cells& cells, const DofMap& dofs);
} // namespace strainmorph

#endif
