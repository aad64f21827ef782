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

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <memory>
#include <vector>

namespace strainmorph
{
class HelperThread;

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
  /// thread as for BlockCholesky (the supernodal factorization keeps to BLAS's own threads).
  explicit SparseCholesky(std::vector<int> slotOfUnknown, HelperThread* helper = nullptr);
  ~SparseCholesky();
  SparseCholesky(const SparseCholesky&) = delete;
  SparseCholesky& operator=(const SparseCholesky&) = delete;

  /// Factorizes the symmetric matrix whose lower triangle is lower (n by n). The pattern is
  /// analysed on the first call; later calls must keep it. True when the matrix is numerically
  /// positive definite (else the factorization must not be used).
  bool factorize(const Eigen::SparseMatrix<double>& lower);
  /// The solution x of A x = rhs (n entries) with the last factorization (with 2 x 2 blocks,
  /// only to single precision after an approximate solve: see below).
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
  /// The same to about single precision, for a preconditioner: with 2 x 2 blocks from a copy of
  /// the factor rounded to float, half the memory a solve reads (1.5 times faster at 100k
  /// vertices, where the factor no longer fits in cache; 8 % at 10k); else solve itself. With
  /// 2 x 2 blocks the first one after a factorization rounds the factor in place
  /// (BlockCholesky::solveApproximately): exact solves must come before it.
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
