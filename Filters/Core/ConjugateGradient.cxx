#include "ConjugateGradient.h"

#include <algorithm>

namespace strainmorph
{
ConjugateGradientResult solveConjugateGradient(const Eigen::SparseMatrix<double>& lower,
  SparseCholesky& M, const Eigen::VectorXd& b, const ConjugateGradientOptions& options,
  Eigen::VectorXd& x)
{
  ConjugateGradientResult result;
  x.setZero(b.size());
  Eigen::VectorXd r = b;
  Eigen::VectorXd z = M.solveApproximately(r);
  Eigen::VectorXd p = z;
  Eigen::VectorXd q(b.size());
  q.noalias() = lower.selfadjointView<Eigen::Lower>() * p;
  double rz = r.dot(z);
  for (;;)
  {
    const double curvature = p.dot(q);
    if (!(curvature > 0.0))
    {
      result.negativeCurvature = true;
      break;
    }
    // The error of x is estimated by the preconditioned residual z = M^-1 r, or by the step
    // about to be taken, alpha p, whose length the curvature of A along p sets, whichever is
    // longer: z alone, from a preconditioner factorized some steps before, can be many times
    // too short where A has softened since (12-14 times against a factorization of A with 30
    // times its shift, in the tests; the step's length 1.5-2 times too long there), and the
    // step alone too short where A is stiffer along p but not in other directions of the error
    // (on the letter morphs, frames solved on to a hundredth of the tolerance then moved up to
    // 4,710 times it, against 324 with z alone).
    const double alpha = rz / curvature;
    result.errorEstimate = std::max(z.norm(), std::abs(alpha) * p.norm());
    x += alpha * p;
    const double norm = x.norm();
    result.converged =
      result.errorEstimate <= std::max(options.relativeTolerance * norm, options.absoluteTolerance);
    const double finishMargin = options.finishTolerance - options.finishModel.errorAfter(norm);
    const bool finishing =
      options.finishTolerance > 0.0 && finishMargin > 0.5 * options.finishTolerance;
    if ((result.converged && (!finishing || result.errorEstimate < finishMargin)) ||
      result.iterations == options.maximumIterations)
    {
      break;
    }
    r -= alpha * q;
    z = M.solveApproximately(r);
    ++result.iterations;
    const double rzNext = r.dot(z);
    p = z + (rzNext / rz) * p;
    rz = rzNext;
    q.noalias() = lower.selfadjointView<Eigen::Lower>() * p;
  }
  return result;
}
} // namespace strainmorph
