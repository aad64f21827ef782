/**
 * @file ConjugateGradient.h
 * @brief Conjugate gradients on a tangent, preconditioned by the factorization of a nearby one.
 *
 * The tangents of one morph change slowly from iterate to iterate and frame to frame, so the
 * Cholesky factor of an earlier one makes a strong preconditioner: a few solves with it replace
 * a new factorization, which costs about ten of them.
 */
#ifndef strainmorph_ConjugateGradient_h
#define strainmorph_ConjugateGradient_h

#include "SparseCholesky.h"

#include <Eigen/Core>
#include <Eigen/SparseCore>

namespace strainmorph
{
/// When to stop.
struct ConjugateGradientOptions
{
  /// Stop when the error estimate is at most this fraction of the solution's norm...
  double relativeTolerance = 1e-2;
  /// ... or at most this (an absolute floor, in the solution's units).
  double absoluteTolerance = 0.0;
  /// Give up after this many iterations (each one preconditioner solve and one product).
  int maximumIterations = 8;
  /// A caller's stop that the solution's norm predicts (off at 0): while an iterate x is at
  /// least minimumFinishNorm long and quadraticConstant |x|^2 is below half of finishTolerance,
  /// the solve goes on past the tolerances above, within its budget, until quadraticConstant
  /// |x|^2 plus the error estimate is below finishTolerance too (a Newton step whose predicted
  /// error then ends the Newton solve).
  double finishTolerance = 0.0;
  double quadraticConstant = 0.0;
  double minimumFinishNorm = 0.0;
};

/// Outcome of one solve.
struct ConjugateGradientResult
{
  /// The error estimate reached the tolerance.
  bool converged = false;
  /// Iterations taken (preconditioner solves: one more).
  int iterations = 0;
  /// A search direction p with p^T A p <= 0 was met: A is not positive definite.
  bool negativeCurvature = false;
  /// The last error estimate, |M^-1 (b - A x)|.
  double errorEstimate = 0.0;
};

/// Solves A x = b from x = 0, A symmetric with lower triangle lower (n by n), preconditioned by
/// the factorization M (of an n by n symmetric positive definite matrix). The error estimate is
/// the preconditioned residual M^-1 (b - A x), which equals the error when M = A. x (n) receives
/// the last iterate whatever the outcome.
ConjugateGradientResult solveConjugateGradient(const Eigen::SparseMatrix<double>& lower,
  const SparseCholesky& M, const Eigen::VectorXd& b, const ConjugateGradientOptions& options,
  Eigen::VectorXd& x);
} // namespace strainmorph

#endif
