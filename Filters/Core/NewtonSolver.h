/**
 * @file NewtonSolver.h
 * @brief Newton-Raphson (Eq. 11) for the positions whose strain best matches a target.
 *
 * Safeguards beyond the paper: when the exact tangent (Eq. 10) is not positive definite, each
 * element's tangent is projected to positive semi-definite (a Gauss-Newton-like fallback); steps
 * backtrack until W decreases (Armijo) and no cell inverts, so the iterate is always valid.
 */
#ifndef strainmorph_NewtonSolver_h
#define strainmorph_NewtonSolver_h

#include "Energy.h"

#include <Eigen/SparseCholesky>

#include <memory>
#include <vector>

namespace strainmorph
{
/// Stopping rules.
struct NewtonOptions
{
  /// Stop when the Frobenius norm of the Newton step is below this (a length).
  double stepTolerance = 1e-9;
  /// Give up after this many Newton steps.
  int maximumIterations = 50;
};

/// How a solve ended.
enum class NewtonStatus
{
  Converged,
  MaximumIterations,
  /// No step along the Newton direction decreased W without inverting a cell.
  LineSearchFailed
};

/// Outcome of one solve.
struct NewtonResult
{
  NewtonStatus status = NewtonStatus::MaximumIterations;
  /// Newton steps taken (linear solves).
  int iterations = 0;
  /// Iterations that used the projected tangent.
  int projectedIterations = 0;
  /// W at the returned positions.
  double residual = 0.0;
  /// Norm of each full Newton step, in order (for convergence-rate checks).
  std::vector<double> stepNorms;
};

/// Solver state reused across solves on one mesh: dofs, tangent pattern, symbolic factorization.
struct NewtonWorkspace
{
  DofMap dofs;
  TangentPattern pattern;
  /// Sparse LDL^T of the tangent; its symbolic analysis is done on first use and then reused.
  std::unique_ptr<Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower>> factorization;
  bool patternAnalysed = false;
};

/// Prepares a workspace for cells on vertexCount vertices with the dofs fixedDofs held.
NewtonWorkspace makeNewtonWorkspace(
  const Cells& cells, Eigen::Index vertexCount, const std::vector<int>& fixedDofs);

/// Minimizes W for target starting from V (#V by 2, every cell valid: corner areas above
/// target.minimumCornerArea), which receives the result; fixed dofs keep their values. V stays
/// valid whatever the outcome.
NewtonResult solveNewton(const StrainTarget& target, const NewtonOptions& options,
  NewtonWorkspace& workspace, Points& V);
} // namespace strainmorph

#endif
