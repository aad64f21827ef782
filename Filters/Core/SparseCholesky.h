/**
 * @file SparseCholesky.h
 * @brief Cholesky factorization of a sparse symmetric matrix, its pattern analysed once.
 *
 * Small systems use Eigen's simplicial LL^T; systems of at least supernodalThreshold unknowns
 * use CHOLMOD's supernodal LL^T when StrainMorph is built with SuiteSparse (about 3 times
 * faster at 200k unknowns with OpenBLAS; slower than the simplicial one below some 50k).
 */
#ifndef strainmorph_SparseCholesky_h
#define strainmorph_SparseCholesky_h

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>
#include <vector>

namespace strainmorph
{
/// A fill-reducing order (approximate minimum degree) of the unknowns of the symmetric matrix
/// whose lower triangle is lower (n by n): entry i is the position of unknown i (a permutation
/// of 0 .. n - 1).
std::vector<int> fillReducingOrder(const Eigen::SparseMatrix<double>& lower);

class SparseCholesky
{
public:
  /// Unknowns from which the supernodal factorization is used (when available).
  static constexpr Eigen::Index supernodalThreshold = 50000;

  /// ordered: the unknowns are in a fill-reducing order already (fillReducingOrder), which the
  /// simplicial factorization then keeps, with no permuted copy of the matrix and no
  /// permutation in solves; else it orders them itself (approximate minimum degree). The
  /// supernodal one always orders them itself.
  explicit SparseCholesky(bool ordered = false);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// Factorizes the symmetric matrix whose lower triangle is lower (n by n). The pattern is
  /// analysed on the first call; later calls must keep it. True when the matrix is numerically
  /// positive definite (else the factorization must not be used).
  bool factorize(const Eigen::SparseMatrix<double>& lower);
  /// The solution x of A x = rhs (n entries) with the last factorization.
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
  /// "cholmod-supernodal" or "eigen-simplicial", once factorize has chosen.
  const char* backend() const;

private:
  struct Implementation;
  std::unique_ptr<Implementation> implementation;
};
} // namespace strainmorph

#endif
