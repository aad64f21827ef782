/**
 * @file Morph.h
 * @brief A whole strain-field morph (paper, steps 1-5): setup once, then frames on request.
 *
 * Frames are solved in time order from the source, each warm-started from an extrapolation of
 * up to four before it, and cached; any frame therefore equals what a sequential run returns.
 * The factorization that preconditions the solves is kept from frame to frame, and dropped when
 * a solve does not go on from the frame solved last (a block start, the continuation back from
 * the target, a frame between steps), so that a run of frames gives the same result whatever
 * was solved before it.
 */
#ifndef strainmorph_Morph_h
#define strainmorph_Morph_h

#include "Interpolation.h"
#include "NewtonSolver.h"
#include "Progress.h"
#include "RigidMotion.h"
#include "Status.h"

#include <limits>
#include <map>
#include <optional>
#include <vector>

namespace strainmorph
{
/// How in-between positions are made.
enum class MorphMethod
{
  /// The paper's method: positions whose strain best matches the interpolated strain.
  StrainField,
  /// Baseline: V(t) = (1 - t) X + t Y.
  LinearVertex
};

/// Everything a morph is configured by.
struct MorphOptions
{
  MorphMethod method = MorphMethod::StrainField;
  Interpolation interpolation = Interpolation::PrincipalStretch;
  /// Translation (a) and rotation (b) reference vertices; -1 chooses automatically.
  ReferencePoints reference;
  /// Frames including source and target, at uniform times k / (count - 1). At least 2.
  int numberOfTimeSteps = 31;
  /// Newton stops when its step (or, see predictConvergence, the error it predicts a step
  /// leaves) is below tolerance times the larger of the source's and the target's bounding-box
  /// diagonals (the larger shape sets the accuracy a length can have).
  double tolerance = 1e-6;
  /// Newton steps allowed per solve before it is refined in time (halved, up to 6 times). Hard
  /// pairs, whose steps are mostly projected and barrier-limited, need hundreds, the hardest
  /// (a spiral against a compact glyph) a few thousand; a halving throws away a failed solve's
  /// progress, so a small budget costs more than it saves.
  int maximumIterations = 3000;
  /// Newton may also stop on a predicted error below half the tolerance (see
  /// NewtonOptions::predictConvergence); false waits for a step below the tolerance.
  bool predictConvergence = true;
  /// Sub-steps each frame interval is split into (a homotopy in time, in place of Eq. 12);
  /// a sub-step that does not converge is halved again, up to 6 times (its second half only
  /// when the first converged).
  int continuationSteps = 1;
  /// First step of a block solved without the steps before it (time-parallel runs: each
  /// process solves one contiguous block). This step is solved straight from the source in
  /// about sqrt(blockStartStep) continuation sub-steps, and the steps after it follow on from it;
  /// steps before it are still solved from the source in order. 0 = no block.
  int blockStartStep = 0;
  /// Threads that solve the steps; 0 = one per core. With more than one, on meshes of at least
  /// BlockCholesky::twoThreadBlocks vertices (and below the supernodal threshold) with fewer
  /// than 70 steps per thread, each factorization and its solves take two threads (split along
  /// the elimination tree; the steps are solved in order, agreeing with a sequential run to
  /// rounding). Otherwise, and with the threads left, the first request for a step not yet
  /// solved solves all steps from there to the target, split into contiguous blocks of about
  /// equal cost (balancedBlockStarts) solved at once. Every block after the first starts
  /// straight from the source, as a time-parallel process's block does, so the steps agree
  /// with a sequential run to the tolerance, not bit for bit; each block keeps a copy of the
  /// setup and a factorization of its own (memory grows with the blocks).
  int threads = 1;
};

/// Solver work spent on a frame, over all its sub-steps; for a frame the continuation from the
/// source left unconverged, also the steps continued back from the target to it for its sake.
struct SolverWork
{
  /// Newton steps.
  int iterations = 0;
  /// Tangent factorizations among them (the other steps were solved iteratively).
  int factorizations = 0;
  /// Factorizations of the projected tangent (where the exact one was not positive definite).
  int projectedFactorizations = 0;
  /// Conjugate gradient iterations of the iterative steps.
  int conjugateGradientIterations = 0;

  SolverWork& operator+=(const SolverWork& other)
  {
    iterations += other.iterations;
    factorizations += other.factorizations;
    projectedFactorizations += other.projectedFactorizations;
    conjugateGradientIterations += other.conjugateGradientIterations;
    return *this;
  }
};

/// A solved configuration, in the rigid-motion-free frame.
struct FrameSolution
{
  double time = 0.0;
  /// #V by 2 positions in the frame where A is the origin and B lies on +x.
  Points local;
  SolverWork work;
  /// W at local.
  double residual = 0.0;
  /// Norm of the last Newton step (a length; when converged, below the step tolerance or with a
  /// predicted remaining error below half of it).
  double lastStep = 0.0;
  bool converged = true;
  /// The request was aborted during this solve (Morph::keepGoing): the solution is not kept.
  bool aborted = false;
  /// d local / dt, where known (the ends of the path, once a solve has started from them);
  /// else empty.
  Points slope;
};

/// One frame as users see it.
struct Frame
{
  double time = 0.0;
  /// #V by 2 world positions.
  Points positions;
  /// Achieved strain of every cell relative to the source, in the rigid-normalized axes
  /// (A -> B along +x): #C by 3.
  StrainField cellStrain;
  /// Per cell (#C): how far its strain is from the interpolated strain of time t that the
  /// frame was solved for (CellMeasures::mismatch of Energy.h, a strain): 0 where the frame
  /// matches that field, large where the field is incompatible and the frame had to depart.
  Eigen::VectorXd strainMismatch;
  /// Per cell (#C): its area over its area in the source (1 where the area is kept).
  Eigen::VectorXd areaRatio;
  SolverWork work;
  double residual = 0.0;
  double lastStep = 0.0;
  bool converged = true;
  /// Cells that are inverted or degenerate (only LinearVertex can produce them).
  Eigen::Index invalidCells = 0;
  /// The request was aborted by its progress callback; the frame is empty.
  bool aborted = false;
};

/// Setup and solver state of one morph.
struct Morph
{
  MorphOptions options;
  Points source;
  Points target;
  ReferencePoints reference;
  RigidFrame sourceFrame;
  RigidFrame targetFrame;
  /// Source in its frame: the reference shape of all strains; its cells are the morph's,
  /// reordered counter-clockwise if the input was clockwise.
  ReferenceGeometry geometry;
  /// Target strain at every quadrature point (#Q by 3), with its interpolation's invariants.
  StrainPath targetPath;
  /// Per cell, the smallest corner area any frame may give it: a small fraction of the smaller
  /// of its source and target ones, so that no frame comes near degenerate cells.
  Eigen::VectorXd minimumCornerArea;
  double stepTolerance = 0.0;
  NewtonWorkspace workspace;
  /// Solution of each time step once solved.
  std::vector<std::optional<FrameSolution>> steps;
  /// Solutions of the steps continued back from the target, solved only down to steps the
  /// continuation from the source leaves unconverged.
  std::vector<std::optional<FrameSolution>> backwardSteps;
  /// Solutions at requested times between steps.
  std::map<double, FrameSolution> offStepFrames;
  /// Number of frame solves so far (each cached frame is solved once).
  int framesSolved = 0;
  /// Time of the last frame solved (NaN before the first): a solve that does not go on from it
  /// drops the kept factorization, so that a frame depends only on the run it continues.
  double lastSolvedTime = std::numeric_limits<double>::quiet_NaN();
  /// While a request solves steps, asked during each solve (every
  /// NewtonOptions::keepGoingInterval Newton steps): false aborts the request there; else empty.
  std::function<bool()> keepGoing;
};

/// Validates the inputs (see validateMeshPair; reference ids in range, distinct and apart in both
/// shapes; options in range) and prepares morph.
Status createMorph(const Points& source, const Points& target, const Cells& cells,
  const MorphOptions& options, Morph& morph);

/// The objective a frame minimizes, strain is its target strain field (#Q by 3; it must outlive
/// the result): W with the barrier that keeps corner areas off their minimum (Energy.h).
StrainTarget frameObjective(const Morph& morph, const StrainField& strain);

/// The true error of solved step k (0 < k < numberOfTimeSteps - 1): how far its positions move
/// when Newton goes on, without predicted stops, to a hundredth of the tolerance (a length, in
/// the Frobenius norm of the step tolerance); NaN when the step is not solved or that solve
/// fails. The next frame solved then starts afresh, as after any solve out of order.
double stepError(Morph& morph, int k);

/// Splits the steps [first, end) into at most blocks contiguous blocks of about equal cost, for
/// threads to solve at once: a step costs 1, and a block that starts straight from the source
/// (every block but the first, and the first too when firstStartsFresh) costs as much more as
/// its ceil(sqrt(start)) continuation sub-steps are measured to. Returns the start of each
/// block, first first, increasing, each block at least one step long; fewer than blocks when
/// the steps are too few to gain from more (and one block for blocks < 1).
std::vector<int> balancedBlockStarts(int first, int end, int blocks, bool firstStartsFresh);

/// Time of step k, k / (numberOfTimeSteps - 1).
double stepTime(const Morph& morph, int step);

/// The frame at time t (clamped to [0, 1]); t = 0 and t = 1 return source and target exactly.
/// progress, when given, hears of each frame solved for this request, and again every
/// NewtonOptions::keepGoingInterval Newton steps within one, and may abort it (a frame cut short
/// is not kept).
Frame morphFrame(Morph& morph, double t, const ProgressCallback& progress = {});
} // namespace strainmorph

#endif
