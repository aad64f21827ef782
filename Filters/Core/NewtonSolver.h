/**
 * @file NewtonSolver.h
 * @brief Newton-Raphson (Eq. 11) for the positions whose strain best matches a target.
 *
 * Safeguards beyond the paper: when the exact tangent (Eq. 10) is not positive definite, each
 * element's tangent is projected to positive semi-definite (a Gauss-Newton-like fallback); steps
 * backtrack until W decreases (Armijo) and no cell inverts, so the iterate is always valid.
 *
 * Factorization reuse: the tangents of nearby iterates and frames are nearly equal, so the
 * factorization of an earlier one preconditions conjugate gradients on the current one (a few
 * solves instead of a factorization). The factorization is kept in the workspace across solves
 * and renewed when a step's solves cost more than the average step since the factorization,
 * counting the factorization in (the renewal rule: a fresh one then pays for itself), when
 * conjugate gradients do not converge within their budget or meet negative curvature, when
 * the line search rejects their step, or when the kept factorization is of a projected tangent.
 * Every step is thus a Newton step on the current tangent to a relative accuracy of
 * iterativeTolerance, and converges as Newton does.
 */
#ifndef strainmorph_NewtonSolver_h
#define strainmorph_NewtonSolver_h

#include "ConjugateGradient.h"
#include "Energy.h"
#include "SparseCholesky.h"


#include <functional>
#include <limits>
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
  int maximumIterations = 500;
  /// Solve with conjugate gradients preconditioned by a kept factorization while they converge
  /// within budget; false factorizes the current tangent at every step (plain Newton).
  bool reuseFactorization = true;
  /// Relative accuracy of an iterative Newton step (error estimate over step norm).
  double iterativeTolerance = 1e-2;
  /// Conjugate gradient iterations an iterative step may take before a refactorization.
  int maximumIterativeSteps = 8;
  /// The cost of a factorization in solves with it (7-9 measured with Eigen's simplicial LDL^T
  /// from 100 to 20k unknowns; the benchmark prints both times), for the choice of when to
  /// refactorize.
  double factorizationCost = 8.0;
  /// Also stop after a full step on the exact tangent, in a solve that took no projected step,
  /// whose predicted remaining error is below half the step tolerance: the error the
  /// convergence seen so far predicts for the step (NewtonWorkspace::convergence, a
  /// ConvergenceModel), plus the iterative solve's error estimate; conjugate gradients go on to
  /// reach that when it is near. The stop is confirmed by the next step that the kept
  /// factorization gives from the step's end (a gradient and one solve), which must be below
  /// half the step tolerance too. This saves the confirming Newton step (an assembly and a
  /// solve) that a step just above the tolerance otherwise needs.
  bool predictConvergence = true;
  /// Asked every keepGoingInterval Newton steps when set: false stops the solve (status
  /// Aborted), so that a long solve can be given up.
  std::function<bool()> keepGoing;
  static constexpr int keepGoingInterval = 8;
};

/// How a solve ended.
enum class NewtonStatus
{
  Converged,
  MaximumIterations,
  /// No step along the Newton direction decreased W without inverting a cell.
  LineSearchFailed,
  /// options.keepGoing said to stop.
  Aborted
};

/// Outcome of one solve.
struct NewtonResult
{
  NewtonStatus status = NewtonStatus::MaximumIterations;
  /// Newton steps taken (linear solves).
  int iterations = 0;
  /// Iterations that used the projected tangent.
  int projectedIterations = 0;
  /// Tangent factorizations (the rest of the iterations were solved iteratively).
  int factorizations = 0;
  /// Conjugate gradient iterations, over all iterative steps (failed ones included).
  int conjugateGradientIterations = 0;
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
  /// The second thread of factorizations, solves and evaluations; null on one thread.
  std::unique_ptr<HelperThread> helper;
  /// Factorization of a tangent; its symbolic analysis is done on first use and then reused.
  std::unique_ptr<SparseCholesky> factorization;
  /// The cells split as the factorization's two threads split the dofs, once it has (else no
  /// partition).
  CellPartition cellPartition;
  /// Whether factorization holds a positive definite factorization (kept across solves).
  bool factorizationValid = false;
  /// Whether it is of a projected tangent (the exact one was not positive definite). The next
  /// step then factorizes rather than trying conjugate gradients on the exact tangent, which
  /// converged in 593 of 7,410 such tries on the letter morphs.
  bool factorizationProjected = false;
  /// Newton steps since the last factorization, the solves they took, and those of the last.
  int stepsSinceFactorization = 0;
  int solvesSinceFactorization = 0;
  int lastStepSolves = 0;
  /// The convergence seen in consecutive Newton steps after a full step s_k on the factorized
  /// exact tangent, kept across solves.
  ConvergenceModel convergence;
};

/// Forgets what earlier solves left in workspace (the kept factorization, the convergence
/// constant), so that the next solve depends only on its own start.
void forgetEarlierSolves(NewtonWorkspace& workspace);

/// Prepares a workspace for cells on vertexCount vertices with the dofs fixedDofs held. With
/// two threads or more, a mesh of at least BlockCholesky::twoThreadBlocks vertices gets a
/// helper thread: factorizations and solves run on both threads where the factorization's
/// elimination tree splits (SparseCholesky), and so do evaluations of W with a gradient or
/// tangent, cells split alike.
NewtonWorkspace makeNewtonWorkspace(const Cells& cells, Eigen::Index vertexCount,
  const std::vector<int>& fixedDofs, int threads = 1);

/// A workspace with the dofs and tangent pattern of like, and a factorization (and, for two
/// threads or more, a helper thread) of its own, as makeNewtonWorkspace would make it.
NewtonWorkspace workspaceLike(const NewtonWorkspace& like, int threads);

/// Minimizes W for target starting from V (#V by 2, every cell valid: corner areas above
/// target.minimumCornerArea), which receives the result; fixed dofs keep their values. V stays
/// valid whatever the outcome.
NewtonResult solveNewton(const StrainTarget& target, const NewtonOptions& options,
  NewtonWorkspace& workspace, Points& V);

/// The slope dV/dt of the path of minimizers at V, a minimizer of W for target (its gradient
/// zero there), given the target ahead at a time dt later (or earlier, dt < 0): by the implicit
/// function theorem, the solve of H slope = -(gradient for ahead - gradient for target) / dt
/// with H the exact tangent at V, to first order in dt (W's gradient is linear in the target
/// strain). slope is #V by 2, zero at the fixed dofs. H's factorization replaces the one kept
/// in workspace. False, slope unchanged, when H is not positive definite.
bool pathSlope(const StrainTarget& target, const StrainTarget& ahead, double dt,
  NewtonWorkspace& workspace, const Points& V, Points& slope);
} // namespace strainmorph

#endif
