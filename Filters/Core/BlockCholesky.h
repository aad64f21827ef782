/**
 * @file BlockCholesky.h
 * @brief Sparse LL^T of a symmetric matrix whose unknowns come in pairs, in 2 x 2 blocks.
 *
 * The morph's unknowns are the x and y of each vertex, which couple to the same vertices: its
 * tangent, and its Cholesky factor, are sparse in 2 x 2 blocks. Factorized block by block (the
 * up-looking Cholesky of Davis, "Direct Methods for Sparse Linear Systems", 2006, CSparse's
 * cs_chol, with 2 x 2 blocks for numbers), a factor needs one index for four values rather than
 * one for each, and its inner loops are small dense products: on the morph's tangents from 1k to
 * 100k vertices, 3-4.5 times faster than Eigen's scalar simplicial LL^T (each in its own
 * minimum-degree order), and solves with it 1.6-2.6 times faster.
 *
 * A factor larger than singlePrecisionBytes in double is stored in single precision, each block
 * rounded as it is computed (the sums in double), and the later rows are computed from the
 * rounded blocks: L is the exact factor of a matrix within single-precision rounding of A's, in
 * half the memory, at the same speed, and its solves read half the memory (1.5 times faster at
 * 100k vertices). It is most of the morph's memory: with a factor in double, the bent bar's peak
 * beyond the frames was 1.95 KB per vertex at 10k vertices and 2.49 at 100k; with this one (and
 * the morph's cells kept once) 1.55 and 1.87. Smaller factors stay in double, rounded in place
 * for the preconditioner's solves once the exact ones are done: stored in single precision,
 * their nearly singular tangents (the hard shape pairs' projected ones, shifted until positive
 * definite) were refused where double accepts them, and their solves needed more refinement
 * (30 random pairs of 195-1,154 vertices: 16 % slower, a spiral 64 %).
 *
 * On two threads, the elimination tree is split into two sets of whole subtrees of about equal
 * solve cost plus the shared blocks above them (the subtrees' ancestors); the blocks are
 * renumbered in that order (each set, then the shared blocks: a topological order of the
 * same tree, so the factor's fill is the same), each set is factorized and solved on its own
 * thread, and the shared blocks after (forwards) or before (backwards) them. Each thread also
 * factorizes its set's columns of the shared rows, so that only the shared columns remain.
 */
#ifndef strainmorph_BlockCholesky_h
#define strainmorph_BlockCholesky_h

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include <array>
#include <limits>
#include <vector>

namespace strainmorph
{
class HelperThread;
template <typename Scalar>
struct FactorArrays;

/// How a factor is stored: in single precision from a size on (see BlockCholesky), or always one
/// way.
enum class FactorPrecision
{
  Automatic,
  Single,
  Double
};

class BlockCholesky
{
public:
  /// slotOfUnknown[i] = 2 b + c: unknown i is component c (0 or 1) of block b, blocks numbered
  /// 0 .. #blocks - 1 in elimination order (a fill-reducing one). A block may hold only one
  /// unknown; its other component is then decoupled (an identity row in the factorization).
  /// With a helper thread (which must outlive this), a matrix of at least twoThreadBlocks
  /// blocks whose elimination tree splits well (see above) is factorized and solved on this
  /// thread and the helper; else on this thread alone. precision: how L is stored.
  explicit BlockCholesky(std::vector<int> slotOfUnknown, HelperThread* helper = nullptr,
    FactorPrecision precision = FactorPrecision::Automatic);
  ~BlockCholesky();
  BlockCholesky(const BlockCholesky&) = delete;
  BlockCholesky& operator=(const BlockCholesky&) = delete;

  /// The fewest blocks worth two threads: below, a solve takes tens of microseconds, and
  /// waking the helper thread is a good part of that (the bent bar with 31 frames on two
  /// threads against one: 1.0 at 2.6k vertices, 1.08 at 3.8k, 1.37 at 5k).
  static constexpr int twoThreadBlocks = 4000;
  /// The size of a factor in double from which it is stored in single precision (with
  /// FactorPrecision::Automatic): about what a core's caches hold, beyond which solves are bound
  /// by reading the factor (the bent bar's at 10k vertices: 7.7 MB).
  static constexpr size_t singlePrecisionBytes = size_t(4) << 20;

  /// Factorizes the symmetric matrix whose lower triangle is lower (n by n, n the size of
  /// slotOfUnknown, compressed). The block pattern is analysed on the first call; later calls
  /// must keep the pattern. True when the matrix is numerically positive definite (its smallest
  /// pivot above smallestPivotRatio times its largest, squared); false also for a matrix of
  /// another size or number of entries, or not compressed. When false, the factorization must
  /// not be used.
  bool factorize(const Eigen::SparseMatrix<double>& lower, double smallestPivotRatio);

  /// The solution x of A x = rhs (n entries) with the last factorization; to single
  /// precision (a relative error of about 10^-7 times A's condition number) where
  /// solvesInSinglePrecision (SparseCholesky::solve refines it).
  Eigen::VectorXd solve(const Eigen::VectorXd& rhs) const;
  /// The same from L in single precision, which halves the memory a solve reads: for a
  /// preconditioner. With L stored in double, the first one after a factorization rounds L in
  /// place, its double values then gone until the next factorization: a solve needing them
  /// must come first. (A second array for the rounded copy was a sixth of the morph's peak
  /// memory beyond its frames at 10k vertices.)
  Eigen::VectorXd solveApproximately(const Eigen::VectorXd& rhs);
  /// Whether L is stored in single precision (known after the first factorize).
  bool storesSinglePrecision() const { return singlePrecision; }
  /// Whether solve is in single precision: L stored so, or rounded by solveApproximately.
  bool solvesInSinglePrecision() const { return singlePrecision || roundedToSingle; }

  /// Whether factorizations and solves run on two threads (known after the first factorize).
  bool usesTwoThreads() const { return helper != nullptr; }
  /// With two threads, each unknown's part: 0 or 1 for the threads' own, 2 for the shared
  /// blocks (rows of both parts' columns); on one thread, empty.
  std::vector<int> unknownParts() const;

private:
  /// The pivots of the rows factorized, and whether all were positive.
  struct Pivots
  {
    double smallest = std::numeric_limits<double>::infinity();
    double largest = 0.0;
    bool positive = true;
  };

  void analyse(const Eigen::SparseMatrix<double>& lower);
  void analysePattern(const Eigen::SparseMatrix<double>& lower);
  /// Splits the elimination tree for two threads and renumbers the blocks (slotOfUnknown,
  /// slotUsed) to match, setting partEnd; false, with nothing changed, when no split gains
  /// enough (the constants in BlockCholesky.cxx).
  bool renumberForTwoThreads();
  /// Pushes the blocks of row k of L (block columns j < k), in topological order, onto
  /// stack[top ..), and returns top.
  int rowPattern(int k, std::vector<int>& stack);
  /// Rows [begin, end) of L (all their blocks below in the elimination tree already done) of
  /// the matrix whose lower triangle has values, with x a zero work block per block and next
  /// the fill position of each column.
  template <typename Scalar>
  void factorizeRows(int begin, int end, const double* values, std::vector<Eigen::Matrix2d>& x,
    std::vector<int>& next, Pivots& pivots);
  /// On two threads, after part's rows: the shared rows' blocks in part's columns, and what
  /// they take off the shared blocks of their rows (into sharedRowUpdates[part]).
  template <typename Scalar>
  void factorizeSharedRowsInPart(
    int part, const double* values, std::vector<Eigen::Matrix2d>& x, std::vector<int>& next);
  /// On two threads, after both parts: the rest of the shared rows.
  template <typename Scalar>
  void factorizeSharedRows(
    const double* values, std::vector<Eigen::Matrix2d>& x, std::vector<int>& next, Pivots& pivots);
  /// The factorization's working arrays: work blocks x, fill positions next, and L's.
  template <typename Scalar>
  FactorArrays<Scalar> arrays(std::vector<Eigen::Matrix2d>& x, std::vector<int>& next);
  /// Block p of the upper block triangle (blockEntries) from the lower triangle's values.
  Eigen::Matrix2d matrixBlock(int p, const double* values) const;
  /// Factorizes what is left, d, of row k's diagonal block and appends it to L (and the
  /// reciprocals of its diagonal to pivotReciprocals), through a; false when d is not
  /// positive definite.
  template <typename Scalar>
  bool appendDiagonal(
    int k, const Eigen::Matrix2d& d, const FactorArrays<Scalar>& a, Pivots& pivots) const;
  /// factorize, L stored as Scalar, the lower triangle's values given.
  template <typename Scalar>
  bool factorizeWith(const double* values, double smallestPivotRatio);
  /// Rounds the values of L's block columns [firstColumn, endColumn), stored in double, to
  /// single precision in place, packed from the start of their own bytes in doubleValues, so
  /// that each thread can round its own part. (Rounded on one thread after the factorization, a
  /// two-thread factorization at 10k vertices took 8.7 ms instead of 6.8.)
  void roundToSingle(int firstColumn, int endColumn);
  /// solve with L's values read as Scalar (as stored, or single once rounded).
  template <typename Scalar>
  Eigen::VectorXd solveWith(const Eigen::VectorXd& rhs) const;

  std::vector<int> slotOfUnknown;
  FactorPrecision precision = FactorPrecision::Automatic;
  int blockCount = 0;
  /// The helper thread offered, and the one used (null on one thread).
  HelperThread* availableHelper = nullptr;
  HelperThread* helper = nullptr;
  /// The upper block triangle of the matrix, by block columns: column k holds the blocks
  /// (i, k), i <= k, rows ascending.
  std::vector<int> matrixStart, matrixRow;
  /// For each of those blocks, 4 per block (column-major 2 x 2), the index of its entry in the
  /// values of the lower triangle factorized (an entry off the diagonal of a diagonal block
  /// has both its places), or noEntry, or unitEntry for the diagonal of a missing unknown. The
  /// factorization reads the matrix through it: a copy of the blocks' values (32 bytes per
  /// block to this one's 16, and the copying) was 6 % of the morph's peak memory at 10k.
  std::vector<int> blockEntries;
  /// The number of stored entries of the lower triangle analysed.
  Eigen::Index entryCount = 0;
  /// The elimination tree of the blocks.
  std::vector<int> parent;
  /// L by block columns: the diagonal block first, then the blocks below it, rows ascending;
  /// the blocks' values column-major, in singleValues when singlePrecision, else doubleValues
  /// (rounded to single precision in place once roundedToSingle).
  std::vector<int> factorStart, factorRow;
  bool singlePrecision = false;
  bool roundedToSingle = false;
  std::vector<float> singleValues;
  std::vector<double> doubleValues;
  /// 1 / each diagonal entry of L's diagonal blocks (2 per block), for the factorization and
  /// the solves.
  std::vector<double> pivotReciprocals;
  /// Marks for rowPattern, and which of the 2 #blocks slots hold unknowns.
  std::vector<int> marks;
  std::vector<char> slotUsed;
  /// Blocks [0, partEnd[0]) and [partEnd[0], partEnd[1]) are the two threads' parts, the rest
  /// shared; on one thread, both ends are #blocks.
  std::array<int, 2> partEnd{ { 0, 0 } };
  /// For each block column of the parts, its first block in a shared row (its column's end
  /// if none).
  std::vector<int> firstSharedEntry;
  /// For each shared row (from partEnd[1]), its shared blocks left of the diagonal, ascending:
  /// sharedPatternBlocks[sharedPatternStart[k - partEnd[1]] ..).
  std::vector<int> sharedPatternStart, sharedPatternBlocks;
  /// For each part, what its columns take off the shared rows: per shared row, its diagonal
  /// block, then its shared pattern's blocks, 4 values each.
  std::array<std::vector<double>, 2> sharedRowUpdates;
};
} // namespace strainmorph

#endif
