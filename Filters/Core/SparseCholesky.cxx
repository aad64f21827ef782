#include "SparseCholesky.h"

#include "BlockCholesky.h"
#include "ConjugateGradient.h"

#include <Eigen/OrderingMethods>
#include <Eigen/SparseCholesky>

#include <utility>
#ifdef STRAINMORPH_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace strainmorph
{
namespace
{
/// Below this ratio of the smallest to the largest pivot a factorization counts as singular.
constexpr double smallestPivotRatio = 1e-13;

#ifdef STRAINMORPH_HAVE_CHOLMOD
/// CHOLMOD's supernodal LL^T, quiet, with its reciprocal condition estimate (min/max pivot).
class Supernodal : public Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>
{
public:
  Supernodal()
  {
    // Non-positive pivots are expected (the exact tangent is tried first) and are reported
    // through info(), not printed.
    cholmod().print = 0;
    cholmod().error_handler = nullptr;
  }
  double pivotRatio() { return cholmod_rcond(m_cholmodFactor, &cholmod()); }
};
#endif

/// Factorizes lower with a simplicial LL^T, its pattern analysed on the first call.
bool factorizeSimplicial(
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower>& simplicial, bool& analysed,
  const Eigen::SparseMatrix<double>& lower)
{
  if (!analysed)
  {
    simplicial.analyzePattern(lower);
    analysed = true;
  }
  // LL^T stops at the first non-positive pivot: an indefinite tangent costs less to reject.
  simplicial.factorize(lower);
  if (simplicial.info() != Eigen::Success)
  {
    return false;
  }
  const Eigen::VectorXd pivots = simplicial.matrixL().nestedExpression().diagonal().cwiseAbs2();
  return pivots.size() == 0 || pivots.minCoeff() > smallestPivotRatio * pivots.maxCoeff();
}
} // namespace

std::vector<int> fillReducingOrder(const Eigen::SparseMatrix<double>& lower)
{
  const Eigen::SparseMatrix<double> symmetric = lower.selfadjointView<Eigen::Lower>();
  // AMD gives, for each position, the unknown put there; the order is its inverse.
  Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> unknownAt;
  Eigen::AMDOrdering<int>()(symmetric, unknownAt);
  const Eigen::PermutationMatrix<Eigen::Dynamic, Eigen::Dynamic, int> positionOf =
    unknownAt.inverse();
  const int* positions = positionOf.indices().data();
  return std::vector<int>(positions, positions + positionOf.size());
}

struct SparseCholesky::Implementation
{
  bool analysed = false;
  Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> simplicial;
  /// Null when the unknowns are not in pairs.
  std::unique_ptr<BlockCholesky> block;
#ifdef STRAINMORPH_HAVE_CHOLMOD
  std::unique_ptr<Supernodal> supernodal;
#endif
};

SparseCholesky::SparseCholesky()
  : implementation(std::make_unique<Implementation>())
{
}

SparseCholesky::SparseCholesky(
  std::vector<int> slotOfUnknown, HelperThread* helper, FactorPrecision precision)
  : implementation(std::make_unique<Implementation>())
{
  implementation->block =
    std::make_unique<BlockCholesky>(std::move(slotOfUnknown), helper, precision);
}

SparseCholesky::~SparseCholesky() = default;

bool SparseCholesky::factorize(const Eigen::SparseMatrix<double>& lower)
{
  Implementation& self = *implementation;
#ifdef STRAINMORPH_HAVE_CHOLMOD
  if (!self.analysed && lower.rows() >= supernodalThreshold)
  {
    self.supernodal = std::make_unique<Supernodal>();
  }
  if (self.supernodal)
  {
    if (!self.analysed)
    {
      self.supernodal->analyzePattern(lower);
      self.analysed = true;
    }
    self.supernodal->factorize(lower);
    // CHOLMOD stops at the first non-positive pivot and reports it; rcond is (min/max L_ii)^2.
    return self.supernodal->info() == Eigen::Success &&
      self.supernodal->pivotRatio() > smallestPivotRatio;
  }
#endif
  return self.block ? self.block->factorize(lower, smallestPivotRatio)
                    : factorizeSimplicial(self.simplicial, self.analysed, lower);
}

Eigen::VectorXd SparseCholesky::solve(
  const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& rhs)
{
#ifdef STRAINMORPH_HAVE_CHOLMOD
  if (implementation->supernodal)
  {
    return implementation->supernodal->solve(rhs);
  }
#endif
  if (!implementation->block)
  {
    return implementation->simplicial.solve(rhs);
  }
  BlockCholesky& block = *implementation->block;
  Eigen::VectorXd x = block.solve(rhs);
  if (!block.solvesInSinglePrecision())
  {
    return x;
  }
  // Iterative refinement: each correction takes the error down by a factor of about the
  // factor's relative error, which the corrections show (c = |d| over the previous |d|, the
  // first over |x|), so that the error left after a correction d is about c |d|. (On the bent
  // bar's tangents, 1k to 100k vertices, c was 1.6e-5 to 5.7e-4, and one correction left
  // 3.8e-10 to 3.4e-7 of |x|.)
  double previous = x.norm();
  for (int k = 0; k < maximumRefinements; ++k)
  {
    const Eigen::VectorXd correction =
      block.solve(rhs - lower.selfadjointView<Eigen::Lower>() * x);
    x += correction;
    const double length = correction.norm();
    if (length * (length / previous) <= refinedAccuracy * x.norm())
    {
      return x;
    }
    if (!(length < 0.5 * previous))
    {
      break;
    }
    previous = length;
  }
  // Refinement does not contract where the rounding of the factor is amplified by the condition
  // number to the solution's size; conjugate gradients, preconditioned by it, still converge.
  ConjugateGradientOptions refinement;
  refinement.relativeTolerance = refinedAccuracy;
  refinement.maximumIterations = maximumRefinements;
  solveConjugateGradient(lower, *this, rhs, refinement, x);
  return x;
}

Eigen::VectorXd SparseCholesky::solveApproximately(const Eigen::VectorXd& rhs)
{
#ifdef STRAINMORPH_HAVE_CHOLMOD
  if (implementation->supernodal)
  {
    return implementation->supernodal->solve(rhs);
  }
#endif
  return implementation->block ? implementation->block->solveApproximately(rhs)
                               : implementation->simplicial.solve(rhs);
}

const char* SparseCholesky::backend() const
{
#ifdef STRAINMORPH_HAVE_CHOLMOD
  if (implementation->supernodal)
  {
    return "cholmod-supernodal";
  }
#endif
  return implementation->block ? "block-simplicial" : "eigen-simplicial";
}

int SparseCholesky::threads() const
{
#ifdef STRAINMORPH_HAVE_CHOLMOD
  if (implementation->supernodal)
  {
    return 1;
  }
#endif
  return implementation->block && implementation->block->usesTwoThreads() ? 2 : 1;
}

std::vector<int> SparseCholesky::unknownParts() const
{
  return threads() == 2 ? implementation->block->unknownParts() : std::vector<int>();
}
} // namespace strainmorph
