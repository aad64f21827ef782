/**
 * @file NewtonSolver.h
 * @brief Newton-Raphson (Eq. 11) for the positions whose strain best matches a target.
 *
 * Safeguards beyond the paper: when the exact tangent (Eq. 10) is not positive definite, each
 * element's tangent is projected to positive semi-definite (a Gauss-Newton-like fallback); steps
 * backtrack until W decreases (Armijo) and no cell inverts, so the iterate is always valid.
 *
 * Factorization reuse: a positive definite factorization from an earlier iterate still gives a
 * descent direction, and near the solution it is nearly the current tangent. So a solve keeps
 * it while its steps shrink fast enough and are taken in full, and refactorizes when they do
 * not (a modified Newton method; each refactorized step is a true Newton step). Each solve
 * starts with a fresh factorization: one carried over from the previous frame measured worse
 * (its first steps contract poorly on the bent bar), and a solve then depends only on its start,
 * not on which frames were solved before it.
 */
#ifndef strainmorph_NewtonSolver_h
#define strainmorph_NewtonSolver_h

#include "Energy.h"
#include "SparseCholesky.h"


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
  /// Keep the factorization of an earlier step's tangent while it converges fast enough; false
  /// factorizes the current tangent at every step (plain Newton).
  bool reuseFactorization = true;
  /// A step taken with a kept factorization must be at most this fraction of the step before it,
  /// or the next step refactorizes.
  double maximumContraction = 0.5;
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
  /// Tangent factorizations (the rest of the iterations reused one).
  int factorizations = 0;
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
  /// Factorization of the tangent; its symbolic analysis is done on first use and then reused.
  std::unique_ptr<SparseCholesky> factorization;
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
