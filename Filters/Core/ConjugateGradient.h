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

#include <algorithm>
#include <cmath>
#include <limits>

namespace strainmorph
{
/// What consecutive Newton steps s_k, s_k+1 have shown of their convergence, and the error a
/// step is predicted to leave.
struct ConvergenceModel
{
  /// The largest ratio s_k+1 / s_k^2 seen (NaN before any): the constant of quadratic
  /// convergence.
  double constant = std::numeric_limits<double>::quiet_NaN();
  /// The shortest s_k it was seen on (infinite before any).
  double scale = std::numeric_limits<double>::infinity();

  bool known() const { return std::isfinite(constant); }
  /// Takes in a step s_k followed by s_k+1.
  void record(double step, double next)
  {
    const double ratio = next / (step * step);
    constant = known() ? std::max(constant, ratio) : ratio;
    scale = std::min(scale, step);
  }
  /// How far below the scale the quadratic law is trusted (see errorAfter).
  static constexpr double quadraticRange = 300.0;
  /// The error left by a step of norm s: constant s^2 for steps down to 1/quadraticRange of
  /// the scale, and below that constant s scale, the contraction seen at the scale. (A constant
  /// seen on long steps only, before convergence is quadratic, can be much too small for far
  /// shorter ones: on the bent bar at 10k vertices, 0.0035 from a step of 5.8 against 0.54 at a
  /// step of 0.005; closer in, Newton only contracts faster. A range of 1,000 left a frame of a
  /// 115-vertex bar with 11 frames, solved without the path's slope, 23 times above the
  /// tolerance. A range of 100 was too short once the first frame starts along the slope: its
  /// constant then comes from a step of 0.11, and on the 10k bar with 31 frames each later step
  /// of 4.8e-4 needed a confirming one, 59 Newton steps against 32.) Infinite before any ratio.
  double errorAfter(double s) const
  {
    return known() ? constant * s * (quadraticRange * s >= scale ? s : scale)
                   : std::numeric_limits<double>::infinity();
  }
};

/// When to stop.
struct ConjugateGradientOptions
{
  /// Stop when the error estimate is at most this fraction of the solution's norm...
  double relativeTolerance = 1e-2;
  /// ... or at most this (an absolute floor, in the solution's units).
  double absoluteTolerance = 0.0;
  /// Give up after this many iterations (each one preconditioner solve and one product).
  int maximumIterations = 8;
  /// A caller's stop that the solution's norm predicts (off at 0): while the error that
  /// finishModel predicts an iterate x to leave, as a Newton step, is below half of
  /// finishTolerance, the solve goes on past the tolerances above, within its budget, until
  /// that error plus the error estimate is below finishTolerance too (a Newton step whose
  /// predicted error then ends the Newton solve).
  double finishTolerance = 0.0;
  ConvergenceModel finishModel;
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
  /// The last error estimate (see solveConjugateGradient).
  double errorEstimate = 0.0;
};

/// Solves A x = b from x = 0, A symmetric with lower triangle lower (n by n), preconditioned by
/// the factorization M (of an n by n symmetric positive definite matrix), applied in single
/// precision (SparseCholesky::solveApproximately). Each iteration steps along its direction p
/// (the preconditioned residual z = M^-1 (b - A x), conjugated) by the length A's curvature
/// along p gives. The error estimate of the iterate a step leaves is the longer of z and that
/// step (z alone underestimates the error where A is softer than M, as an older factorization
/// can be). x (n) receives the last iterate, after the last step, whatever the outcome.
ConjugateGradientResult solveConjugateGradient(const Eigen::SparseMatrix<double>& lower,
  SparseCholesky& M, const Eigen::VectorXd& b, const ConjugateGradientOptions& options,
  Eigen::VectorXd& x);
} // namespace strainmorph

#endif
