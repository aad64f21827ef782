#include "Morph.h"

#include "BlockCholesky.h"
#include "Extrapolation.h"
#include "MeshValidation.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <cmath>
#include <functional>
#include <future>
#include <memory>
#include <thread>
#include <utility>

namespace strainmorph
{
namespace
{
constexpr int maximumBisections = 6;
/// What each continuation sub-step of a block start straight from the source costs, in steps
/// solved one after another (see balancedBlockStarts): 2.3-3.5 measured on the bent bar with
/// 31 and 301 frames at 1k and 10k vertices.
constexpr double blockStartSubstepCost = 3.0;
/// Steps per thread below which two threads serve each factorization rather than a
/// time-parallel block each (bent bar at 10k vertices on 2 threads, fastest of 2-3: 61 frames
/// 0.63 against 0.87 s, 101 frames 0.89 against 1.11 s, 151 frames 1.22-1.29 against 1.28 s,
/// 301 frames 2.56 against 1.83 s; sequentially 1.67 s with 151 frames, 3.05 s with 301).
constexpr int timeParallelStepsPerThread = 70;
/// No frame may shrink a cell's corner below this fraction of its smaller endpoint one.
constexpr double minimumCornerAreaFraction = 1e-4;
/// Corners below this many times that minimum (a tenth of the smaller endpoint corner) feel the
/// barrier: 100 left 17 of the 1,624 frames of the 56 letter pairs unconverged, 1,000 leaves 3.
constexpr double barrierActivation = 1000.0;

Status checkOptions(const MorphOptions& options)
{
  if (options.numberOfTimeSteps < 2)
  {
    return failureOf("NumberOfTimeSteps must be at least 2 (source and target), not ",
      options.numberOfTimeSteps);
  }
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance))
  {
    return failureOf("Tolerance must be a positive number, not ", options.tolerance);
  }
  if (options.maximumIterations < 1)
  {
    return failureOf(
      "MaximumNumberOfIterations must be at least 1, not ", options.maximumIterations);
  }
  if (options.continuationSteps < 1)
  {
    return failureOf("ContinuationSteps must be at least 1, not ", options.continuationSteps);
  }
  if (options.blockStartStep < 0 || options.blockStartStep >= options.numberOfTimeSteps)
  {
    return failureOf("BlockStartStep must lie in [0, NumberOfTimeSteps - 1 = ",
      options.numberOfTimeSteps - 1, "], not ", options.blockStartStep);
  }
  if (options.threads < 0)
  {
    return failureOf("NumberOfThreads must be 0 (one per core) or more, not ", options.threads);
  }
  return Status::success();
}

Status checkReference(const ReferencePoints& requested, const ReferencePoints& chosen,
  const Points& source, const Points& target)
{
  const Eigen::Index count = source.rows();
  for (const int id : { requested.a, requested.b })
  {
    if (id < -1 || id >= count)
    {
      return failureOf("reference point id ", id, " is out of range: the meshes have ", count,
        " points (use -1 for automatic)");
    }
  }
  if (chosen.a == chosen.b)
  {
    return failureOf("reference points A and B are the same point (id ", chosen.a, ")");
  }
  for (const auto& [V, name] : { std::pair{ &source, "source" }, std::pair{ &target, "target" } })
  {
    const double gap = (V->row(chosen.a) - V->row(chosen.b)).norm();
    if (!(gap > 1e-9 * boundingBoxDiagonal(*V)))
    {
      return failureOf("reference points A (id ", chosen.a, ") and B (id ", chosen.b,
        ") coincide in the ", name);
    }
  }
  return Status::success();
}

/// Most data (solutions, and slopes where known) a warm start extrapolates from (4: a cubic).
constexpr int historyLength = 4;
/// Times a warm start along the line through the last two solutions is halved towards the
/// latest one while it inverts a cell.
constexpr int maximumWarmStartHalvings = 6;

/// The solutions a solve starts from, nearest first: the latest one (never null) and up to
/// historyLength - 1 before it (null where there are none).
struct History
{
  std::array<const FrameSolution*, historyLength> solutions{};

  const FrameSolution& latest() const { return *solutions[0]; }
  /// This history followed by next.
  History then(const FrameSolution& next) const
  {
    History result;
    result.solutions[0] = &next;
    std::copy(solutions.begin(), solutions.end() - 1, result.solutions.begin() + 1);
    return result;
  }
};

/// The configuration to start a solve at time t from: the polynomial through the history's
/// latest solutions and the slopes known there (either way in time; a cubic at most; the
/// oldest datum dropped first, a slope before its solution), extrapolated to t, from the
/// highest degree the history allows down to a line, the first guess that keeps every cell
/// valid; else the line's guess moved halfway to the latest solution, up to
/// maximumWarmStartHalvings times, until it does (the letter morphs take 3 % fewer Newton steps
/// than when restarting at the latest solution); else the latest solution. A frame of a smooth
/// path thus starts within O(h^n) of its solution for steps h and n data; the first frames
/// from an end of the path gain an order from its slope.
Points warmStart(const Morph& morph, const History& history, double t)
{
  const auto& solutions = history.solutions;
  std::vector<double> times;
  std::vector<bool> isSlope;
  std::vector<const Points*> data;
  std::vector<bool> converged;
  for (int i = 0; i < historyLength && solutions[i]; ++i)
  {
    times.push_back(solutions[i]->time);
    isSlope.push_back(false);
    data.push_back(&solutions[i]->local);
    converged.push_back(solutions[i]->converged);
    if (solutions[i]->slope.size() > 0)
    {
      times.push_back(solutions[i]->time);
      isSlope.push_back(true);
      data.push_back(&solutions[i]->slope);
      converged.push_back(solutions[i]->converged);
    }
  }
  // Beyond a line, only through converged solutions: unconverged ones are off the smooth path,
  // and a higher degree amplifies their scatter.
  int count = std::min(static_cast<int>(data.size()), historyLength);
  for (int i = 0; i < count; ++i)
  {
    count = converged[i] ? count : std::max(2, i);
  }
  for (; count >= 2; --count)
  {
    const Eigen::VectorXd weights = hermiteWeights(
      { times.begin(), times.begin() + count }, { isSlope.begin(), isSlope.begin() + count }, t);
    if (weights.size() == 0)
    {
      continue;
    }
    Points guess = Points::Zero(history.latest().local.rows(), 2);
    for (int i = 0; i < count; ++i)
    {
      guess += weights(i) * *data[i];
    }
    if (countInvalidCells(guess, morph.geometry.cells, &morph.minimumCornerArea) == 0)
    {
      return guess;
    }
    if (count == 2)
    {
      // Even the line inverts a cell: part of the way along it. From the latest solution
      // itself, Newton would have to cover the whole change of the frame, whose W there can be
      // a hundred times that at the solution.
      const Points& latest = history.latest().local;
      for (int halving = 1; halving <= maximumWarmStartHalvings; ++halving)
      {
        guess = 0.5 * (guess + latest);
        if (countInvalidCells(guess, morph.geometry.cells, &morph.minimumCornerArea) == 0)
        {
          return guess;
        }
      }
    }
  }
  return history.latest().local;
}

FrameSolution solveAt(Morph& morph, const History& history, double t)
{
  FrameSolution solution;
  solution.time = t;
  solution.local = warmStart(morph, history, t);
  const StrainField strain = interpolateStrains(morph.targetPath, t);
  const StrainTarget target = frameObjective(morph, strain);
  NewtonOptions newton;
  newton.stepTolerance = morph.stepTolerance;
  newton.maximumIterations = morph.options.maximumIterations;
  newton.predictConvergence = morph.options.predictConvergence;
  newton.keepGoing = morph.keepGoing;
  const NewtonResult result = solveNewton(target, newton, morph.workspace, solution.local);
  solution.work = { result.iterations, result.factorizations, result.projectedIterations,
    result.conjugateGradientIterations };
  solution.lastStep = result.stepNorms.empty() ? 0.0 : result.stepNorms.back();
  solution.residual = result.residual;
  solution.converged = result.status == NewtonStatus::Converged;
  solution.aborted = result.status == NewtonStatus::Aborted;
  return solution;
}

/// Solves time t from history; a solve that fails is replaced by two half steps, down to the
/// last halving level. The second half is halved again only when the first converged.
FrameSolution solveTowards(Morph& morph, const History& history, double t, int depth)
{
  FrameSolution attempt = solveAt(morph, history, t);
  if (attempt.converged || attempt.aborted || depth == maximumBisections)
  {
    return attempt;
  }
  const FrameSolution half =
    solveTowards(morph, history, 0.5 * (history.latest().time + t), depth + 1);
  if (half.aborted)
  {
    return half;
  }
  // From a half step that failed even with its own halvings, the rest gets one more solve.
  // Halving it again too cost up to 2^levels more solves and converged no more frames on the
  // 56 letter, 60 random and 29 glyph pairs measured; without it, the 2 of them with frames
  // stuck against cells about to invert took 1.8 and 3 times fewer Newton steps.
  FrameSolution refined = half.converged ? solveTowards(morph, history.then(half), t, depth + 1)
                                         : solveAt(morph, history.then(half), t);
  refined.work += attempt.work;
  refined.work += half.work;
  refined.converged = refined.converged && half.converged;
  return refined;
}

/// Gives end, step 0 or the last (exact solutions, W = 0), its slope along the path unless it
/// has one, for the warm starts of the steps next to it. Returns the work (a factorization, or
/// none). The first solve from the end then factorizes its own tangent: its steps measure
/// Newton's convergence for the predicted stops, which steps preconditioned by the end's
/// tangent did not (the 1k-vertex bar took 45 Newton steps for 31 frames against 30).
SolverWork giveEndSlope(Morph& morph, FrameSolution& end)
{
  if (end.slope.size() > 0)
  {
    return {};
  }
  // W's gradient is linear in the target strain: the difference quotient errs only by the
  // strain interpolation's curvature, O(dt), and by rounding, about 1e-16 / dt relative.
  constexpr double slopeTimeStep = 1e-6;
  const double dt = end.time == 0.0 ? slopeTimeStep : -slopeTimeStep;
  const StrainField here = interpolateStrains(morph.targetPath, end.time);
  const StrainField ahead = interpolateStrains(morph.targetPath, end.time + dt);
  forgetEarlierSolves(morph.workspace);
  pathSlope(frameObjective(morph, here), frameObjective(morph, ahead), dt, morph.workspace,
    end.local, end.slope);
  forgetEarlierSolves(morph.workspace);
  SolverWork work;
  work.factorizations = 1;
  return work;
}

/// Solves time t from history in substeps sub-steps.
FrameSolution advance(Morph& morph, const History& history, double t, int substeps)
{
  const double start = history.latest().time;
  if (start != morph.lastSolvedTime)
  {
    forgetEarlierSolves(morph.workspace);
  }
  // Reserved up front: the history points into it.
  std::vector<FrameSolution> solved;
  solved.reserve(substeps);
  History current = history;
  SolverWork work;
  bool converged = true;
  for (int s = 1; s <= substeps; ++s)
  {
    const double ts = s == substeps ? t : start + (t - start) * s / substeps;
    solved.push_back(solveTowards(morph, current, ts, 0));
    if (solved.back().aborted)
    {
      // The kept factorization and convergence constant are those of a solve cut short.
      forgetEarlierSolves(morph.workspace);
      morph.lastSolvedTime = std::numeric_limits<double>::quiet_NaN();
      return std::move(solved.back());
    }
    work += solved.back().work;
    converged = converged && solved.back().converged;
    current = current.then(solved.back());
  }
  FrameSolution result = std::move(solved.back());
  result.work = work;
  result.converged = converged;
  ++morph.framesSolved;
  morph.lastSolvedTime = t;
  return result;
}

/// When step k did not converge from the source, continues from the target back to step k and
/// keeps whichever solution is better there: a converged one, else the smaller W. (Where the
/// continuation from the source meets cells it may not invert, the target side often still
/// reaches the minimum; the steps after k then follow on from the solution kept.) False when
/// the request was aborted on the way (the steps solved back until then are kept).
bool preferBetterBranch(Morph& morph, int k)
{
  FrameSolution& forward = *morph.steps[k];
  if (forward.converged)
  {
    return true;
  }
  const int last = morph.options.numberOfTimeSteps - 1;
  std::vector<std::optional<FrameSolution>>& backward = morph.backwardSteps;
  if (backward.empty())
  {
    backward.resize(morph.steps.size());
    forward.work += giveEndSlope(morph, *morph.steps[last]);
    backward[last] = morph.steps[last];
  }
  // The steps solved back from the target here are work done for step k, whichever branch is
  // kept (steps solved for an earlier step are not counted again).
  SolverWork backwardWork;
  for (int j = last - 1; j >= k; --j)
  {
    if (!backward[j])
    {
      History history;
      for (int i = 0; i < historyLength && j + 1 + i <= last && backward[j + 1 + i]; ++i)
      {
        history.solutions[i] = &*backward[j + 1 + i];
      }
      FrameSolution solved =
        advance(morph, history, stepTime(morph, j), morph.options.continuationSteps);
      if (solved.aborted)
      {
        return false;
      }
      backward[j] = std::move(solved);
      backwardWork += backward[j]->work;
    }
  }
  const FrameSolution& other = *backward[k];
  if (other.converged || other.residual < forward.residual)
  {
    const SolverWork work = forward.work;
    forward = other;
    forward.work = work;
  }
  forward.work += backwardWork;
  return true;
}

/// Step k's solution if it is cached, else null.
const FrameSolution* cachedStep(const Morph& morph, int k)
{
  return k >= 0 && morph.steps[k] ? &*morph.steps[k] : nullptr;
}

/// The cached steps before step k, nearest first, as far back as they are contiguous.
History historyBefore(const Morph& morph, int k)
{
  History history;
  for (int i = 0; i < historyLength && cachedStep(morph, k - 1 - i); ++i)
  {
    history.solutions[i] = cachedStep(morph, k - 1 - i);
  }
  return history;
}

/// Reports progress; false when the callback asks to abort.
bool report(const ProgressCallback& progress, int done, int needed)
{
  return !progress || progress(needed > 0 ? static_cast<double>(done) / needed : 1.0);
}

/// The first step of the block a request for step is solved in: the block start when step is
/// in the block, else 1.
int firstStepFor(const Morph& morph, int step)
{
  const int blockStart = morph.options.blockStartStep;
  return blockStart > 0 && step >= blockStart ? blockStart : 1;
}

/// Solves step k from history in substeps sub-steps and caches it, with slopeWork added to
/// its work, unless the request is aborted on the way (then nothing is cached for step k, and
/// false).
bool solveStep(Morph& morph, int k, const History& history, int substeps, const SolverWork& slopeWork)
{
  FrameSolution solved = advance(morph, history, stepTime(morph, k), substeps);
  if (solved.aborted)
  {
    return false;
  }
  morph.steps[k] = std::move(solved);
  morph.steps[k]->work += slopeWork;
  if (!preferBetterBranch(morph, k))
  {
    morph.steps[k].reset();
    return false;
  }
  return true;
}

/// Sets morph.keepGoing for the life of this object, then restores the one before.
class KeepGoingScope
{
public:
  KeepGoingScope(Morph& morph, std::function<bool()> keepGoing)
    : morph(morph)
    , before(std::exchange(morph.keepGoing, std::move(keepGoing)))
  {
  }
  ~KeepGoingScope() { morph.keepGoing = std::move(before); }
  KeepGoingScope(const KeepGoingScope&) = delete;
  KeepGoingScope& operator=(const KeepGoingScope&) = delete;

private:
  Morph& morph;
  std::function<bool()> before;
};

/// Solves the steps up to step in order, from the block start when step is in the block;
/// null when progress aborts, between steps or during one (every
/// NewtonOptions::keepGoingInterval Newton steps, progress then hearing the fraction reached so
/// far again). extra counts further solves the request needs after these (for the progress
/// fraction).
const FrameSolution* solvedStepInOrder(
  Morph& morph, int step, const ProgressCallback& progress, int extra)
{
  const int blockStart = morph.options.blockStartStep;
  const int first = firstStepFor(morph, step);
  int needed = extra;
  for (int k = first; k <= step; ++k)
  {
    needed += morph.steps[k] ? 0 : 1;
  }
  int done = 0;
  const KeepGoingScope scope(morph,
    progress ? std::function<bool()>([&]() { return report(progress, done, needed); }) : nullptr);
  if (first == blockStart && !morph.steps[blockStart])
  {
    if (!report(progress, done, needed))
    {
      return nullptr;
    }
    // Straight from the source: sub-steps that grow with the distance, far fewer than steps.
    const int substeps = morph.options.continuationSteps *
      static_cast<int>(std::ceil(std::sqrt(static_cast<double>(blockStart))));
    const SolverWork slopeWork = giveEndSlope(morph, *morph.steps[0]);
    if (!solveStep(morph, blockStart, History{ { &*morph.steps[0] } }, substeps, slopeWork))
    {
      return nullptr;
    }
    ++done;
  }
  for (int k = first == blockStart ? blockStart + 1 : 1; k <= step; ++k)
  {
    if (!morph.steps[k])
    {
      if (!report(progress, done, needed))
      {
        return nullptr;
      }
      const SolverWork slopeWork = k == 1 ? giveEndSlope(morph, *morph.steps[0]) : SolverWork();
      if (!solveStep(morph, k, historyBefore(morph, k), morph.options.continuationSteps, slopeWork))
      {
        return nullptr;
      }
      ++done;
    }
  }
  return report(progress, done, needed) ? &*morph.steps[step] : nullptr;
}

/// The threads options.threads allows (0: one per core).
int allowedThreads(const MorphOptions& options)
{
  return options.threads > 0 ? options.threads
                             : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

/// Threads for each factorization and its solves: two where the 2 x 2 block factorization can
/// use them (vertexCount blocks at least BlockCholesky::twoThreadBlocks, fewer unknowns than
/// the supernodal factorization takes), the morph may use two or more, and the steps are too
/// few for time-parallel blocks to pay for their fresh starts (fewer than
/// timeParallelStepsPerThread per thread); else one.
int factorizationThreads(const MorphOptions& options, Eigen::Index vertexCount)
{
  const int threads = allowedThreads(options);
  const int steps = options.numberOfTimeSteps - 2;
  return threads >= 2 && steps < timeParallelStepsPerThread * threads &&
      vertexCount >= BlockCholesky::twoThreadBlocks &&
      2 * vertexCount < SparseCholesky::supernodalThreshold
    ? 2
    : 1;
}

/// Blocks of steps solved at once: the threads allowed, each block taking a factorization's.
int timeBlocks(const Morph& morph)
{
  return std::max(
    1, allowedThreads(morph.options) / factorizationThreads(morph.options, morph.source.rows()));
}

/// A morph of its own for one block of steps, [blockStart, blockEnd]: the setup of morph
/// (copied), a fresh workspace, morph's cached steps in the block and at both ends.
Morph blockSolver(const Morph& morph, int blockStart, int blockEnd)
{
  Morph block;
  block.options = morph.options;
  block.options.blockStartStep = blockStart;
  block.options.threads = 1;
  block.source = morph.source;
  block.target = morph.target;
  block.reference = morph.reference;
  block.sourceFrame = morph.sourceFrame;
  block.targetFrame = morph.targetFrame;
  block.geometry = morph.geometry;
  block.targetPath = morph.targetPath;
  block.minimumCornerArea = morph.minimumCornerArea;
  block.stepTolerance = morph.stepTolerance;
  block.workspace =
    workspaceLike(morph.workspace, factorizationThreads(morph.options, morph.source.rows()));
  block.steps.resize(morph.steps.size());
  block.steps.front() = morph.steps.front();
  block.steps.back() = morph.steps.back();
  std::copy(morph.steps.begin() + blockStart, morph.steps.begin() + blockEnd + 1,
    block.steps.begin() + blockStart);
  return block;
}

/// Solves, for a request for step (not cached) with morph.options.threads other than 1, every
/// step from the first one not cached to the target (or to the block start), in balanced
/// blocks on threads of their own (this thread solving the first block); false when progress
/// aborts (the steps solved until then are kept). extra counts further solves the request
/// needs after these.
bool solveStepsInBlocks(Morph& morph, int step, const ProgressCallback& progress, int extra)
{
  // To the target, or to the block start for a step before the block.
  const int blockStart = morph.options.blockStartStep;
  const int last = blockStart > step ? blockStart : morph.options.numberOfTimeSteps - 1;
  int first = firstStepFor(morph, step);
  while (morph.steps[first])
  {
    ++first;
  }
  const bool firstStartsFresh = first == blockStart;
  std::vector<int> starts = balancedBlockStarts(first, last, timeBlocks(morph), firstStartsFresh);
  starts.push_back(last);
  const size_t blockCount = starts.size() - 1;
  std::vector<Morph> blocks;
  std::vector<int> needed(blockCount, 0);
  int totalNeeded = extra;
  for (size_t b = 0; b < blockCount; ++b)
  {
    for (int k = starts[b]; k < starts[b + 1]; ++k)
    {
      needed[b] += morph.steps[k] ? 0 : 1;
    }
    totalNeeded += needed[b];
    if (b > 0)
    {
      blocks.push_back(blockSolver(morph, starts[b], starts[b + 1] - 1));
    }
  }
  // Workers only publish how far they are; this thread alone calls progress.
  std::vector<std::atomic<double>> fractions(blockCount);
  std::atomic<bool> aborted{ false };
  auto reportAll = [&]() {
    double done = 0.0;
    for (size_t b = 0; b < blockCount; ++b)
    {
      done += fractions[b].load() * needed[b];
    }
    if (!report(progress, static_cast<int>(done), totalNeeded))
    {
      aborted = true;
    }
    return !aborted;
  };
  if (!reportAll())
  {
    return false; // before any worker starts
  }
  std::vector<std::future<void>> workers;
  for (size_t b = 1; b < blockCount; ++b)
  {
    workers.push_back(std::async(std::launch::async, [&, b]() {
      solvedStepInOrder(blocks[b - 1], starts[b + 1] - 1, [&, b](double fraction) {
        fractions[b] = fraction;
        return !aborted.load();
      }, 0);
    }));
  }
  solvedStepInOrder(morph, starts[1] - 1, [&](double fraction) {
    fractions[0] = fraction;
    return reportAll();
  }, 0);
  for (std::future<void>& worker : workers)
  {
    while (worker.wait_for(std::chrono::milliseconds(20)) != std::future_status::ready)
    {
      reportAll();
    }
    worker.get();
  }
  for (size_t b = 1; b < blockCount; ++b)
  {
    Morph& block = blocks[b - 1];
    for (int k = starts[b]; k < starts[b + 1]; ++k)
    {
      if (!morph.steps[k] && block.steps[k])
      {
        morph.steps[k] = std::move(block.steps[k]);
      }
    }
    morph.framesSolved += block.framesSolved;
  }
  return !aborted && reportAll();
}

/// solvedStepInOrder, or solveStepsInBlocks first when step is not cached and more than one
/// block of steps may be solved at once.
const FrameSolution* solvedStep(Morph& morph, int step, const ProgressCallback& progress, int extra)
{
  if (timeBlocks(morph) == 1 || morph.steps[step])
  {
    return solvedStepInOrder(morph, step, progress, extra);
  }
  return solveStepsInBlocks(morph, step, progress, extra) ? &*morph.steps[step] : nullptr;
}

/// The solution at t, from the cache or solved now; null when progress aborts.
const FrameSolution* solution(Morph& morph, double t, const ProgressCallback& progress)
{
  const int last = morph.options.numberOfTimeSteps - 1;
  const double scaled = t * last;
  // A step's own time k / last, scaled back, can round to either side of k.
  const int nearest = static_cast<int>(std::lround(scaled));
  if (std::abs(scaled - nearest) <= 1e-9 * last)
  {
    return solvedStep(morph, nearest, progress, 0);
  }
  const int below = std::min(last, static_cast<int>(std::floor(scaled)));
  const auto cached = morph.offStepFrames.find(t);
  if (cached != morph.offStepFrames.end())
  {
    return &cached->second;
  }
  const FrameSolution* previous = solvedStep(morph, below, progress, 1);
  if (!previous)
  {
    return nullptr;
  }
  return &morph.offStepFrames
            .emplace(t,
              advance(morph, historyBefore(morph, below + 1), t, morph.options.continuationSteps))
            .first->second;
}

StrainField interpolatedTarget(const Morph& morph, double t)
{
  return interpolateStrains(morph.targetPath, t);
}
} // namespace

Status createMorph(const Points& source, const Points& target, const Cells& cells,
  const MorphOptions& options, Morph& morph)
{
  Cells orientedCells;
  Status status = checkOptions(options);
  if (status.ok)
  {
    status = validateMeshPair(source, target, cells, orientedCells);
  }
  ReferencePoints chosen;
  if (status.ok)
  {
    const bool inRange = options.reference.a < source.rows() && options.reference.b < source.rows();
    chosen = inRange ? chooseReferencePoints(source, target, orientedCells, options.reference)
                     : options.reference;
    status = checkReference(options.reference, chosen, source, target);
  }
  if (!status.ok)
  {
    return status;
  }

  morph = Morph(); // not Morph{}: GCC 12 then warns, wrongly, of an uninitialized Eigen member
  morph.options = options;
  morph.source = source;
  morph.target = target;
  morph.reference = chosen;
  morph.sourceFrame = rigidFrame(source, chosen);
  morph.targetFrame = rigidFrame(target, chosen);
  const Points sourceLocal = toFrame(source, morph.sourceFrame);
  const Points targetLocal = toFrame(target, morph.targetFrame);
  morph.geometry = buildReferenceGeometry(sourceLocal, orientedCells);
  morph.targetPath = strainPath(options.interpolation, quadratureStrains(morph.geometry, targetLocal));
  morph.minimumCornerArea.resize(orientedCells.rows());
  for (Eigen::Index c = 0; c < orientedCells.rows(); ++c)
  {
    morph.minimumCornerArea(c) = minimumCornerAreaFraction *
      std::min(minCornerArea(sourceLocal, orientedCells, c), minCornerArea(targetLocal, orientedCells, c));
  }
  morph.stepTolerance =
    options.tolerance * std::max(boundingBoxDiagonal(source), boundingBoxDiagonal(target));
  // A is held at the origin and B on the x axis: the three rigid-motion dofs.
  morph.workspace = makeNewtonWorkspace(orientedCells, source.rows(),
    { 2 * chosen.a, 2 * chosen.a + 1, 2 * chosen.b + 1 }, factorizationThreads(options, source.rows()));

  const int last = options.numberOfTimeSteps - 1;
  morph.steps.resize(options.numberOfTimeSteps);
  morph.steps[0] = FrameSolution{ 0.0, sourceLocal, {}, 0.0, 0.0, true, false, {} };
  morph.steps[last] = FrameSolution{ 1.0, targetLocal, {}, 0.0, 0.0, true, false, {} };
  return Status::success();
}

StrainTarget frameObjective(const Morph& morph, const StrainField& strain)
{
  return { &morph.geometry, &strain, shearWeight(morph.options.interpolation),
    &morph.minimumCornerArea, barrierActivation };
}

double stepError(Morph& morph, int k)
{
  if (k <= 0 || k + 1 >= morph.options.numberOfTimeSteps || !morph.steps[k])
  {
    return std::numeric_limits<double>::quiet_NaN();
  }
  const StrainField strain =
    interpolateStrains(morph.targetPath, stepTime(morph, k));
  NewtonOptions exact;
  exact.stepTolerance = 0.01 * morph.stepTolerance;
  exact.maximumIterations = morph.options.maximumIterations;
  exact.predictConvergence = false;
  Points refined = morph.steps[k]->local;
  const NewtonResult result = solveNewton(frameObjective(morph, strain), exact, morph.workspace, refined);
  morph.lastSolvedTime = std::numeric_limits<double>::quiet_NaN();
  return result.status == NewtonStatus::Converged ? (refined - morph.steps[k]->local).norm()
                                                  : std::numeric_limits<double>::quiet_NaN();
}

std::vector<int> balancedBlockStarts(int first, int end, int blocks, bool firstStartsFresh)
{
  blocks = std::max(blocks, 1);
  auto startCost = [&](int block, int start) {
    return block > 0 || firstStartsFresh
      ? blockStartSubstepCost * std::ceil(std::sqrt(static_cast<double>(start)))
      : 0.0;
  };
  // The starts for blocks of cost at most budget; empty when they cannot cover the steps.
  auto startsWithin = [&](double budget) {
    std::vector<int> starts;
    for (int start = first; start < end && static_cast<int>(starts.size()) < blocks;)
    {
      const int block = static_cast<int>(starts.size());
      const int length = static_cast<int>(std::floor(budget - startCost(block, start)));
      if (length < 1)
      {
        return std::vector<int>();
      }
      starts.push_back(start);
      start += length;
      if (start >= end)
      {
        return starts;
      }
    }
    return std::vector<int>();
  };
  if (end <= first)
  {
    return { first };
  }
  // The smallest budget that covers the steps, by bisection: one block always does.
  double low = 0.0;
  double high = (end - first) + startCost(0, first);
  while (high - low > 0.25)
  {
    const double middle = 0.5 * (low + high);
    (startsWithin(middle).empty() ? low : high) = middle;
  }
  return startsWithin(high);
}

double stepTime(const Morph& morph, int step)
{
  return static_cast<double>(step) / (morph.options.numberOfTimeSteps - 1);
}

Frame morphFrame(Morph& morph, double t, const ProgressCallback& progress)
{
  t = std::clamp(t, 0.0, 1.0);
  Frame frame;
  frame.time = t;
  const bool interpolated =
    morph.options.method == MorphMethod::LinearVertex || t == 0.0 || t == 1.0;
  if (interpolated)
  {
    frame.positions = (1.0 - t) * morph.source + t * morph.target;
  }
  else
  {
    const FrameSolution* solved = solution(morph, t, progress);
    if (!solved)
    {
      frame.aborted = true;
      return frame;
    }
    frame.positions =
      fromFrame(solved->local, interpolateFrame(morph.sourceFrame, morph.targetFrame, t));
    frame.work = solved->work;
    frame.lastStep = solved->lastStep;
    frame.residual = solved->residual;
    frame.converged = solved->converged;
  }
  // The frame's strain target, made after the solve (which makes its own): strains and areas do
  // not see the rigid motion the frame is placed by, so its world positions serve.
  const StrainField target = interpolatedTarget(morph, t);
  const StrainTarget strainTarget{ &morph.geometry, &target,
    shearWeight(morph.options.interpolation) };
  if (interpolated)
  {
    frame.residual = evaluateObjective(strainTarget, frame.positions, morph.workspace.dofs, nullptr);
  }
  CellMeasures measures = cellMeasures(strainTarget, frame.positions);
  frame.cellStrain = std::move(measures.strain);
  frame.strainMismatch = std::move(measures.mismatch);
  frame.areaRatio = std::move(measures.areaRatio);
  frame.invalidCells = countInvalidCells(frame.positions, morph.geometry.cells);
  return frame;
}
} // namespace strainmorph
