#include "SparseCholesky.h"

#include <Eigen/SparseCholesky>
#ifdef STRAINMORPH_HAVE_CHOLMOD
#include <Eigen/CholmodSupport>
#endif

namespace strainmorph
{
struct SparseCholesky::Implementation
{
  bool analysed = false;
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>, Eigen::Lower> simplicial;
#ifdef STRAINMORPH_HAVE_CHOLMOD
  std::unique_ptr<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>> supernodal;
#endif
};

SparseCholesky::SparseCholesky()
  : implementation(std::make_unique<Implementation>())
{
}

SparseCholesky::~SparseCholesky() = default;

bool SparseCholesky::factorize(const Eigen::SparseMatrix<double>& lower)
{
  Implementation& self = *implementation;
#ifdef STRAINMORPH_HAVE_CHOLMOD
  if (!self.analysed && lower.rows() >= supernodalThreshold)
  {
    self.supernodal =
      std::make_unique<Eigen::CholmodSupernodalLLT<Eigen::SparseMatrix<double>, Eigen::Lower>>();
  }
  if (self.supernodal)
  {
    if (!self.analysed)
    {
      self.supernodal->analyzePattern(lower);
      self.analysed = true;
    }
    self.supernodal->factorize(lower);
    // CHOLMOD stops at the first non-positive pivot and reports it.
    return self.supernodal->info() == Eigen::Success;
  }
#endif
  if (!self.analysed)
  {
    self.simplicial.analyzePattern(lower);
    self.analysed = true;
  }
  self.simplicial.factorize(lower);
  if (self.simplicial.info() != Eigen::Success)
  {
    return false;
  }
  const Eigen::VectorXd& D = self.simplicial.vectorD();
  return D.size() == 0 || D.minCoeff() > 1e-13 * D.cwiseAbs().maxCoeff();
}

Eigen::VectorXd SparseCholesky::solve(const Eigen::VectorXd& rhs) const
{
#ifdef STRAINMORPH_HAVE_CHOLMOD
  if (implementation->supernodal)
  {
    return implementation->supernodal->solve(rhs);
  }
#endif
  return implementation->simplicial.solve(rhs);
}

const char* SparseCholesky::backend() const
{
#ifdef STRAINMORPH_HAVE_CHOLMOD
  if (implementation->supernodal)
  {
    return "cholmod-supernodal";
  }
#endif
  return "eigen-simplicial";
}
} // namespace strainmorph
