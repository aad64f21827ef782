#include "ConjugateGradient.h"

#include <algorithm>

namespace strainmorph
{
ConjugateGradientResult solveConjugateGradient(const Eigen::SparseMatrix<double>& lower,
  const SparseCholesky& M, const Eigen::VectorXd& b, const ConjugateGradientOptions& options,
  Eigen::VectorXd& x)
{
  ConjugateGradientResult result;
  x.setZero(b.size());
  Eigen::VectorXd r = b;
  Eigen::VectorXd z = M.solveApproximately(r);
  Eigen::VectorXd p = z;
  Eigen::VectorXd q(b.size());
  double rz = r.dot(z);
  result.errorEstimate = z.norm();
  if (result.errorEstimate <= options.absoluteTolerance)
  {
    // The whole solution is below the floor: M^-1 b is as good as any iterate would be.
    x = z;
    result.converged = true;
    return result;
  }
  while (result.iterations < options.maximumIterations)
  {
    q.noalias() = lower.selfadjointView<Eigen::Lower>() * p;
    const double curvature = p.dot(q);
    if (!(curvature > 0.0))
    {
      result.negativeCurvature = true;
      break;
    }
    const double alpha = rz / curvature;
    x += alpha * p;
    r -= alpha * q;
    z = M.solveApproximately(r);
    ++result.iterations;
    result.errorEstimate = z.norm();
    const double norm = x.norm();
    result.converged =
      result.errorEstimate <= std::max(options.relativeTolerance * norm, options.absoluteTolerance);
    const double finishMargin = options.finishTolerance - options.finishModel.errorAfter(norm);
    const bool finishing =
      options.finishTolerance > 0.0 && finishMargin > 0.5 * options.finishTolerance;
    if (result.converged && (!finishing || result.errorEstimate < finishMargin))
    {
      break;
    }
    const double rzNext = r.dot(z);
    p = z + (rzNext / rz) * p;
    rz = rzNext;
  }
  return result;
}
} // namespace strainmorph
