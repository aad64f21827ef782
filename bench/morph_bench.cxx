// Benchmark of the strain-field morph on the bent bar at several sizes (prints figures; not a
// test). Usage: strainmorph_morph_bench [largest vertex count for 31 frames, default 20000]
//                                       [largest vertex count for 301 frames, default 20000]
// The sizes: the paper's (115 vertices, 180 frames), then about 100, 1k, 10k, 100k and 1M.
// Cases shorter than 0.2 s are run again for about that long (at most 10 runs) and the fastest
// run is printed, as for the single Newton step and the LinearVertex baseline.
#include "Morph.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <malloc.h>
#include <string>
#include <thread>
#include <vector>

using namespace strainmorph;

namespace
{
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point since)
{
  return std::chrono::duration<double>(Clock::now() - since).count();
}

/// The 1 x 8 bar with nx by ny triangle pairs and its image bent into a half ring.
void bentBar(int nx, int ny, Points& source, Points& target, Cells& cells)
{
  constexpr double pi = 3.14159265358979323846;
  source.resize((nx + 1) * (ny + 1), 2);
  target.resize(source.rows(), 2);
  for (int j = 0; j <= ny; ++j)
  {
    for (int i = 0; i <= nx; ++i)
    {
      const double x = 8.0 * i / nx, y = static_cast<double>(j) / ny - 0.5;
      const int v = j * (nx + 1) + i;
      source.row(v) << x, y;
      target.row(v) << (8.0 / pi - y) * std::cos(pi * x / 8.0), (8.0 / pi - y) * std::sin(pi * x / 8.0);
    }
  }
  cells.resize(2 * nx * ny, 4);
  int c = 0;
  for (int j = 0; j < ny; ++j)
  {
    for (int i = 0; i < nx; ++i)
    {
      const int a = j * (nx + 1) + i, b = a + 1, d = a + nx + 1, e = d + 1;
      cells.row(c++) << a, b, e, -1;
      cells.row(c++) << a, e, d, -1;
    }
  }
}

/// A field of /proc/self/status in megabytes: VmRSS, resident now, or VmHWM, the peak.
double statusMegabytes(const std::string& field)
{
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
  {
    if (line.rfind(field + ":", 0) == 0)
    {
      return std::atof(line.c_str() + field.size() + 1) / 1024.0;
    }
  }
  return 0.0;
}

/// Starts a case's memory count: gives the heap that earlier cases freed back to the system
/// (else this case could reuse it unseen) and restarts the peak there (Linux's clear_refs).
/// Returns the resident memory the case starts from, in megabytes.
double startMemoryCount()
{
  malloc_trim(0);
  std::ofstream("/proc/self/clear_refs") << "5";
  return statusMegabytes("VmRSS");
}

/// Small cases take milliseconds, where the machine's noise is as large: they are run again for
/// about repeatFor seconds (at most maximumRuns times) and the fastest run counts.
constexpr double repeatFor = 0.2;
constexpr int maximumRuns = 10;

/// The fastest of repeated runs of every frame of the morph with options; morph receives the
/// last run's (empty, and NaN returned, when the setup fails).
double fastestRun(const Points& source, const Points& target, const Cells& cells,
  const MorphOptions& options, Morph& morph)
{
  double fastest = std::numeric_limits<double>::infinity();
  const auto runsStart = Clock::now();
  for (int run = 0; run < maximumRuns && (run == 0 || seconds(runsStart) < repeatFor); ++run)
  {
    morph = Morph();
    if (!createMorph(source, target, cells, options, morph).ok)
    {
      return std::numeric_limits<double>::quiet_NaN(); // morph is left empty
    }
    const auto start = Clock::now();
    for (int k = 0; k < options.numberOfTimeSteps; ++k)
    {
      morphFrame(morph, stepTime(morph, k));
    }
    fastest = std::min(fastest, seconds(start));
  }
  return fastest;
}

void run(int nx, int ny, int frames)
{
  Points source, target;
  Cells cells;
  bentBar(nx, ny, source, target, cells);
  const double startMegabytes = startMemoryCount();
  MorphOptions options;
  options.numberOfTimeSteps = frames;
  Morph morph;
  const double total = fastestRun(source, target, cells, options, morph);
  if (morph.steps.empty())
  {
    std::printf("setup failed\n");
    return;
  }
  // The solver's figures, from the cached solutions (the end frames take no work).
  int iterations = 0;
  int factorizations = 0;
  int projected = 0;
  int conjugateGradient = 0;
  double residual = 0.0;
  double lastStep = 0.0;
  for (int k = 1; k + 1 < frames; ++k)
  {
    const FrameSolution& solution = *morph.steps[k];
    iterations += solution.work.iterations;
    factorizations += solution.work.factorizations;
    projected += solution.work.projectedFactorizations;
    conjugateGradient += solution.work.conjugateGradientIterations;
    residual = std::max(residual, solution.residual);
    lastStep = std::max(lastStep, solution.lastStep);
  }

  // One full Newton step on the same mesh: assembly, factorization, solve (fastest of as many
  // runs as the morph had, at most).
  const StrainField strain = interpolateStrains(morph.targetPath, 0.5);
  const StrainTarget problem = frameObjective(morph, strain);
  const Points& middle = morph.steps[frames / 2]->local; // solved above
  Eigen::VectorXd gradient;
  Eigen::VectorXd step;
  double assembly = std::numeric_limits<double>::infinity();
  double factorization = assembly;
  double solve = assembly;
  const auto stepsStart = Clock::now();
  for (int run = 0; run < maximumRuns && (run == 0 || seconds(stepsStart) < repeatFor); ++run)
  {
    const auto stepStart = Clock::now();
    evaluateObjective(problem, middle, morph.workspace.dofs, &gradient, TangentKind::Exact,
      &morph.workspace.pattern);
    double assemblyRun = seconds(stepStart);
    auto factorStart = Clock::now();
    double factorizationRun = 0.0;
    if (!morph.workspace.factorization->factorize(morph.workspace.pattern.matrix))
    {
      // As the solver does: the exact tangent is not positive definite, so the projected one.
      factorizationRun = seconds(factorStart);
      const auto projectedStart = Clock::now();
      evaluateObjective(problem, middle, morph.workspace.dofs, &gradient, TangentKind::Projected,
        &morph.workspace.pattern);
      assemblyRun += seconds(projectedStart);
      factorStart = Clock::now();
      morph.workspace.factorization->factorize(morph.workspace.pattern.matrix);
    }
    factorizationRun += seconds(factorStart);
    const auto solveStart = Clock::now();
    step = morph.workspace.factorization->solve(morph.workspace.pattern.matrix, gradient);
    solve = std::min(solve, seconds(solveStart));
    assembly = std::min(assembly, assemblyRun);
    factorization = std::min(factorization, factorizationRun);
  }
  const double newtonStep = assembly + factorization + solve;

  // The true error of the frames (the solver may stop on a predicted one): each solved frame,
  // or 5 of them on large meshes.
  double largestError = 0.0;
  const int checkEvery = source.rows() <= 20000 ? 1 : std::max(1, (frames - 1) / 4);
  for (int k = 1; k + 1 < frames; k += checkEvery)
  {
    const double error = stepError(morph, k); // NaN (kept) when the solve fails
    largestError = std::isnan(error) ? error : std::max(largestError, error);
  }
  // Peak memory of the strain-field morph (before the runs below add their own), and per vertex
  // beyond the memory the case started from and the frames it keeps (#V x 2 doubles each).
  const double peak = statusMegabytes("VmHWM");
  const double keptMegabytes = frames * source.rows() * 2.0 * sizeof(double) / (1024.0 * 1024.0);
  const double perVertexKilobytes =
    (peak - startMegabytes - keptMegabytes) * 1024.0 / static_cast<double>(source.rows());

  // The same morph on all cores (MorphOptions::threads = 0): time, the blocks, and how far its
  // frames lie from the sequential ones (Frobenius norm, as the tolerance).
  MorphOptions threadedOptions = options;
  threadedOptions.threads = 0;
  Morph threaded;
  const double threadedTotal = fastestRun(source, target, cells, threadedOptions, threaded);
  double largestDifference = 0.0;
  for (int k = 1; k + 1 < frames; ++k)
  {
    largestDifference =
      std::max(largestDifference, (threaded.steps[k]->local - morph.steps[k]->local).norm());
  }
  const int threads = std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  // Each block of steps takes a factorization's threads (one block when two serve each).
  const int factorizationThreads = threaded.workspace.factorization->threads();
  const std::vector<int> blocks =
    balancedBlockStarts(1, frames - 1, std::max(1, threads / factorizationThreads), false);
  std::string blockList;
  for (const int b : blocks)
  {
    blockList += (blockList.empty() ? "" : ", ") + std::to_string(b);
  }
  const double threadedPeak = statusMegabytes("VmHWM");

  options.method = MorphMethod::LinearVertex;
  Morph linear;
  const double linearTotal = fastestRun(source, target, cells, options, linear);

  const double perFrame = total / (frames - 2);
  std::printf("%9ld %6d %9.4f %11.6f %12.3g %7.2f %7.2f %10.3g %9.3g %9.3g %9.3g %8.2f %8.1f %9.3g\n",
    static_cast<long>(source.rows()), frames, total, perFrame,
    source.rows() * (frames - 2) / total, static_cast<double>(iterations) / (frames - 2),
    static_cast<double>(factorizations) / (frames - 2), residual,
    assembly, factorization, solve, perFrame / newtonStep, peak,
    (linearTotal / frames) / perFrame);
  std::printf("           accuracy: max W %.3g, largest last Newton step %.3g, largest error %.3g "
              "(tolerance %.3g); %s, "
              "%d of %d factorizations projected, %.2f conjugate gradient iterations per frame; a step: assembly %.0f%%, factorization %.0f%%, "
              "solve %.0f%%; peak beyond the frames kept %.2f KB per vertex\n",
    residual, lastStep, largestError, morph.stepTolerance, morph.workspace.factorization->backend(), projected,
    factorizations, static_cast<double>(conjugateGradient) / (frames - 2),
    100 * assembly / newtonStep, 100 * factorization / newtonStep, 100 * solve / newtonStep,
    perVertexKilobytes);
  std::printf("           %d threads (blocks from steps %s; %d per factorization): %.4g s, "
              "speed-up %.2f, largest distance from the sequential frames %.3g; peak %.1f MB\n",
    threads, blockList.c_str(), factorizationThreads, threadedTotal,
    total / threadedTotal, largestDifference, threadedPeak);
  std::fflush(stdout);
  (void)step;
}
} // namespace

int main(int argc, char** argv)
{
  const long largest = argc > 1 ? std::atol(argv[1]) : 20000;
  const long largestLong = argc > 2 ? std::atol(argv[2]) : 20000;
  std::printf("bent bar 1 x 8 into a half ring, PrincipalStretch interpolation (the default), tolerance 1e-6 x diagonal\n");
  std::printf("%9s %6s %9s %11s %12s %7s %7s %10s %9s %9s %9s %8s %8s %9s\n", "vertices", "frames",
    "total_s", "s/frame", "vtx-frm/s", "it/frm", "fac/frm", "max_W", "assem_s", "factor_s", "solve_s",
    "frm/step", "peak_MB", "lin/frm");
  run(22, 4, 180); // the paper's size: 115 vertices, 180 frames
  for (const auto [nx, ny] : { std::pair{ 32, 2 }, std::pair{ 100, 9 }, std::pair{ 316, 31 },
         std::pair{ 1000, 99 }, std::pair{ 3162, 315 } })
  {
    if (static_cast<long>(nx + 1) * (ny + 1) > largest)
    {
      break;
    }
    for (const int frames : { 31, 301 })
    {
      if (frames == 301 && static_cast<long>(nx + 1) * (ny + 1) > largestLong)
      {
        continue;
      }
      run(nx, ny, frames);
    }
  }
  return 0;
}
