/**
 * @file SparseCholesky.h
 * @brief Cholesky factorization of a sparse symmetric matrix, its pattern analysed once.
 *
 * Systems whose unknowns come in pairs (the x and y of a vertex) are factorized in 2 x 2
 * blocks (BlockCholesky); others by Eigen's simplicial LL^T. Systems of at least
 * supernodalThreshold unknowns use CHOLMOD's supernodal LL^T when StrainMorph is built with
 * SuiteSparse.
 */
#ifndef strainmorph_SparseCholesky_h
#define strainmorph_SparseCholesky_h

#include "BlockCholesky.h"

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
  /// Unknowns from which the supernodal factorization is used (when available). On the bent
  /// bar's tangents, one BLAS thread, the 2 x 2 block factorization takes 0.42 times
  /// CHOLMOD's time at 81k unknowns, 0.8-0.9 at 204k, 1.1 at 404k and 5.6 at 2M.
  static constexpr Eigen::Index supernodalThreshold = 250000;

  /// Unknowns in no particular order: the factorization orders them itself (approximate
  /// minimum degree).
  SparseCholesky();
  /// Unknowns in pairs, for the 2 x 2 block factorization: slotOfUnknown as for BlockCholesky,
  /// the blocks in a fill-reducing order (fillReducingOrder of the vertices, say); a helper
  /// thread and the factor's precision as for BlockCholesky (the supernodal factorization
  /// keeps to BLAS's own threads, and to double).
  explicit SparseCholesky(std::vector<int> slotOfUnknown, HelperThread* helper = nullptr,
    FactorPrecision precision = FactorPrecision::Automatic);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// Factorizes the symmetric matrix whose lower triangle is lower (n by n). The pattern is
  /// analysed on the first call; later calls must keep it. True when the matrix is numerically
  /// positive definite (else the factorization must not be used).
  bool factorize(const Eigen::SparseMatrix<double>& lower);
  /// The solution x of A x = rhs (n entries) with the last factorization, of lower (n by n, the
  /// matrix factorized: its values as they were then). With 2 x 2 blocks whose solves are in single
  /// precision (BlockCholesky::solvesInSinglePrecision), refined against lower until the relative
  /// error left is predicted below refinedAccuracy (one correction, a single-precision solve and a
  /// product, on the morph's tangents; conjugate gradients, at most maximumRefinements iterations,
  /// where refinement does not contract): close enough for a fresh Newton step to show Newton's
  /// convergence as one solved in double does, in 1.6-1.7 times a double solve's time (the bent bar
  /// at 10k vertices: 1.6 against 0.95 ms).
  Eigen::VectorXd solve(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& rhs);
  static constexpr double refinedAccuracy = 1e-6;
  static constexpr int maximumRefinements = 20;
  /// The same to about single precision, for a preconditioner: with 2 x 2 blocks the single
  /// precision factor's solve (BlockCholesky::solveApproximately: a factor in double is then
  /// rounded in place, and later solves are refined), half the memory a double one reads (1.5 times
  /// faster at 100k vertices, where the factor no longer fits in cache); else solve itself.
  Eigen::VectorXd solveApproximately(const Eigen::VectorXd& rhs);
  /// "cholmod-supernodal", "block-simplicial" or "eigen-simplicial", once factorize has chosen.
  const char* backend() const;
  /// Threads the factorizations and solves run on (1 or 2), once factorize has chosen.
  int threads() const;
  /// On two threads, each unknown's part (BlockCholesky::unknownParts); else empty.
  std::vector<int> unknownParts() const;

private:
  struct Implementation;
  std::unique_ptr<Implementation> implementation;
};
} // namespace strainmorph

#endif
