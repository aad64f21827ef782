// The whole morph: endpoints, rigid motions, analytic stretches, invariances, the bent bar.
#include "Morph.h"
#include "TestMeshes.h"

#include <catch2/catch.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <random>

using namespace strainmorph;
using namespace strainmorph::test;

namespace
{
constexpr double pi = 3.14159265358979323846;

Morph makeMorph(const MeshPair& pair, const MorphOptions& options = {})
{
  Morph morph;
  const Status status = createMorph(pair.source, pair.target, pair.cells, options, morph);
  INFO(status.message);
  REQUIRE(status.ok);
  return morph;
}

std::vector<Frame> allFrames(Morph& morph)
{
  std::vector<Frame> frames;
  for (int k = 0; k < morph.options.numberOfTimeSteps; ++k)
  {
    frames.push_back(morphFrame(morph, stepTime(morph, k)));
  }
  return frames;
}

Eigen::Matrix2d rotation(double angle)
{
  return Eigen::Rotation2Dd(angle).toRotationMatrix();
}

/// Positions Q aligned onto P by the best proper rigid motion (2D Kabsch), then max distance.
double rigidMismatch(const Points& P, const Points& Q)
{
  const Points p = P.rowwise() - P.colwise().mean();
  const Points q = Q.rowwise() - Q.colwise().mean();
  double dot = 0.0, cross = 0.0;
  for (Eigen::Index i = 0; i < p.rows(); ++i)
  {
    dot += q(i, 0) * p(i, 0) + q(i, 1) * p(i, 1);
    cross += q(i, 0) * p(i, 1) - q(i, 1) * p(i, 0);
  }
  const Eigen::Matrix2d R = rotation(std::atan2(cross, dot));
  return ((q * R.transpose()) - p).rowwise().norm().maxCoeff();
}

std::vector<MeshPair> samplePairs()
{
  std::vector<MeshPair> pairs;
  for (const CellKind kind : { CellKind::Triangles, CellKind::Quads, CellKind::Mixed })
  {
    pairs.push_back(bentBar(16, 2, kind));
  }
  Grid grid = makeGrid(5, 4, 2.0, 1.0, CellKind::Mixed);
  std::mt19937 random(3);
  jitterInterior(grid, 5, 4, 0.25, random);
  Eigen::Matrix2d A;
  A << 1.4, 0.5, -0.2, 0.8;
  pairs.push_back({ "sheared mixed grid", grid.points,
    affine(grid.points, rotation(2.0) * A, Eigen::Vector2d(3.0, -1.0)), grid.cells });
  return pairs;
}
} // namespace

TEST_CASE("frames at t = 0 and t = 1 are the source and the target", "[morph]")
{
  for (const MeshPair& pair : samplePairs())
  {
    for (const MorphMethod method : { MorphMethod::StrainField, MorphMethod::LinearVertex })
    {
      MorphOptions options;
      options.method = method;
      options.numberOfTimeSteps = 5;
      Morph morph = makeMorph(pair, options);
      const double diagonal = boundingBoxDiagonal(pair.source);
      const std::vector<Frame> frames = allFrames(morph);
      INFO(pair.name);
      CHECK((frames.front().positions - pair.source).cwiseAbs().maxCoeff() <= 1e-9 * diagonal);
      CHECK((frames.back().positions - pair.target).cwiseAbs().maxCoeff() <= 1e-9 * diagonal);
      CHECK(frames.front().cellStrain.cwiseAbs().maxCoeff() < 1e-12);
      CHECK((frames.back().cellStrain - cellStrains(morph.geometry, pair.target))
              .cwiseAbs()
              .maxCoeff() < 1e-12);
    }
  }
}

TEST_CASE("a frame's strain mismatch is W cell by cell, least for the strain-field morph, and "
          "its area ratios are the cells' areas over the source's",
  "[morph]")
{
  for (const MeshPair& pair : samplePairs())
  {
    MorphOptions options;
    options.numberOfTimeSteps = 5;
    Morph morph = makeMorph(pair, options);
    options.method = MorphMethod::LinearVertex;
    Morph linear = makeMorph(pair, options);
    const std::vector<Frame> frames = allFrames(morph);
    const std::vector<Frame> linearFrames = allFrames(linear);
    for (size_t k = 0; k < frames.size(); ++k)
    {
      INFO(pair.name << ", frame " << k);
      const Frame& frame = frames[k];
      // sum_c A_c m_c^2 / 2 is W (no cell of these morphs nears the barrier), to the rounding
      // of the rigid motion that places the frame (its W can be 10^-16, its residuals 10^-8).
      double halfSum = 0.0, linearHalfSum = 0.0;
      for (Eigen::Index c = 0; c < pair.cells.rows(); ++c)
      {
        const double sourceArea = signedCellArea(morph.source, morph.geometry.cells, c);
        CHECK(frame.areaRatio(c) ==
          Approx(signedCellArea(frame.positions, morph.geometry.cells, c) / sourceArea)
            .epsilon(1e-12));
        halfSum += 0.5 * sourceArea * frame.strainMismatch(c) * frame.strainMismatch(c);
        linearHalfSum +=
          0.5 * sourceArea * linearFrames[k].strainMismatch(c) * linearFrames[k].strainMismatch(c);
      }
      INFO(std::scientific << "W from the mismatch " << halfSum << ", the solver's " << frame.residual);
      CHECK(halfSum == Approx(frame.residual).epsilon(1e-6).margin(1e-24));
      CHECK(linearHalfSum == Approx(linearFrames[k].residual).epsilon(1e-6).margin(1e-24));
      // The strain-field frame minimizes W: the linear vertex frame matches the field no better.
      CHECK(halfSum <= linearHalfSum + 1e-12);
      if (k == 0 || k + 1 == frames.size())
      {
        CHECK(frame.strainMismatch.maxCoeff() < 1e-12);
      }
    }
    CHECK((frames.front().areaRatio.array() - 1.0).abs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("a rigid motion morphs through rigid motions in every mode", "[morph]")
{
  const Grid grid = makeGrid(4, 3, 3.0, 2.0, CellKind::Mixed);
  for (const double angle : { 0.0, 1.0, -2.5, pi, 3.1 })
  {
    const Points target = affine(grid.points, rotation(angle), Eigen::Vector2d(-4.0, 7.0));
    for (const Interpolation mode :
      { Interpolation::Linear, Interpolation::Modified, Interpolation::PrincipalStretch })
    {
      MorphOptions options;
      options.interpolation = mode;
      options.numberOfTimeSteps = 7;
      Morph morph = makeMorph({ "rigid", grid.points, target, grid.cells }, options);
      for (const Frame& frame : allFrames(morph))
      {
        INFO("angle " << angle << ", t " << frame.time);
        CHECK(frame.cellStrain.cwiseAbs().maxCoeff() <= 1e-10);
        CHECK(rigidMismatch(grid.points, frame.positions) < 1e-10);
      }
      // The rotation is interpolated linearly in angle, taking the short way round.
      const Frame middle = morphFrame(morph, 0.5);
      const Eigen::Vector2d axis = (middle.positions.row(morph.reference.b) -
        middle.positions.row(morph.reference.a)).transpose();
      const Eigen::Vector2d axis0 =
        (grid.points.row(morph.reference.b) - grid.points.row(morph.reference.a)).transpose();
      const double turned = std::remainder(
        std::atan2(axis(1), axis(0)) - std::atan2(axis0(1), axis0(0)), 2.0 * pi);
      CHECK(std::abs(std::abs(turned) - std::abs(0.5 * angle)) < 1e-12);
    }
  }
}

TEST_CASE("uniform stretch with Modified changes edge lengths linearly", "[morph]")
{
  for (const CellKind kind : { CellKind::Triangles, CellKind::Quads })
  {
    const int nx = 4, ny = 2;
    const Grid grid = makeGrid(nx, ny, 2.0, 1.0, kind);
    const double sx = 2.5, sy = 0.6;
    const Points target = affine(grid.points,
      rotation(0.8) * Eigen::Matrix2d(Eigen::Vector2d(sx, sy).asDiagonal()),
      Eigen::Vector2d(1.0, 2.0));
    MorphOptions options;
    options.numberOfTimeSteps = 11;
    // Tight: a solve ends within a tenth of the tolerance of the exact minimizer.
    options.tolerance = 1e-12;
    // A and B on one row of the grid: the reference x axis is the stretch axis.
    options.reference = { 0, nx };
    Morph morph = makeMorph({ "stretch", grid.points, target, grid.cells }, options);
    for (const Frame& frame : allFrames(morph))
    {
      const double t = frame.time;
      const double width = (frame.positions.row(nx) - frame.positions.row(0)).norm();
      const double height = (frame.positions.row(ny * (nx + 1)) - frame.positions.row(0)).norm();
      INFO("t " << t);
      CHECK(width == Approx(2.0 * (1.0 + t * (sx - 1.0))).epsilon(1e-9));
      CHECK(height == Approx(1.0 * (1.0 + t * (sy - 1.0))).epsilon(1e-9));
      CHECK(frame.residual < 1e-18);
    }
  }
}

TEST_CASE("a strong shear in three frames converges by refining the time step", "[morph]")
{
  const Grid grid = makeGrid(6, 6, 1.0, 1.0, CellKind::Mixed);
  Eigen::Matrix2d shear;
  shear << 1.0, 2.5, 0.0, 1.0;
  const Points target = affine(grid.points, shear, Eigen::Vector2d::Zero());
  for (const Interpolation mode :
    { Interpolation::Linear, Interpolation::Modified, Interpolation::PrincipalStretch })
  {
    MorphOptions options;
    options.interpolation = mode;
    options.numberOfTimeSteps = 3;
    options.reference = { 0, 6 };
    // W's zero is checked far below what the default tolerance promises (a stop on the error
    // predicted after a step leaves W near 1e-16 there): the solver is tightened, not the check.
    options.tolerance = 1e-9;
    Morph morph = makeMorph({ "shear", grid.points, target, grid.cells }, options);
    const Frame middle = morphFrame(morph, 0.5);
    INFO("mode " << static_cast<int>(mode));
    CHECK(middle.converged);
    CHECK(middle.invalidCells == 0);
    // Every interpolated strain here is uniform, hence compatible: W reaches zero.
    INFO("W " << middle.residual);
    CHECK(middle.residual < 1e-16);
    const StrainVector expected = interpolateStrain(
      mode, greenLagrangeStrain(shear), 0.5);
    CHECK((middle.cellStrain.rowwise() - expected.transpose()).cwiseAbs().maxCoeff() < 1e-7);
  }
}

namespace
{
/// A strongly sheared square with timeSteps steps whose every solve fails: one Newton step per
/// solve and a tolerance no step meets.
Morph failingShearMorph(int timeSteps)
{
  const Grid grid = makeGrid(6, 6, 1.0, 1.0, CellKind::Mixed);
  Eigen::Matrix2d shear;
  shear << 1.0, 2.5, 0.0, 1.0;
  MorphOptions options;
  options.numberOfTimeSteps = timeSteps;
  options.reference = { 0, 6 };
  options.maximumIterations = 1;
  options.tolerance = 1e-15;
  return makeMorph(
    { "shear", grid.points, affine(grid.points, shear, Eigen::Vector2d::Zero()), grid.cells }, options);
}
} // namespace

TEST_CASE("a frame that cannot converge costs a bounded number of solves", "[morph]")
{
  // Every solve fails. A failed solve is halved, and the rest of the way from a half step that
  // failed even with its own halvings gets one more solve: at most 2 x 6 + 1 = 13 solves of one
  // step for the frame from the source, and as many back from the target, where halving the
  // rest again too took 2^7 - 1 = 127 each.
  Morph morph = failingShearMorph(3);
  const Frame middle = morphFrame(morph, 0.5);
  CHECK_FALSE(middle.converged);
  CHECK(middle.invalidCells == 0);
  CHECK(middle.work.iterations <= 2 * 13);
}

TEST_CASE("a frame's work counts the steps solved back from the target for it, once", "[morph]")
{
  // Every solve fails, and a frame solved either way takes exactly 13 one-step solves (see
  // above). Step 1 is left unconverged from the source, so steps 3, 2 and 1 are solved back
  // from the target; steps 2 and 3, unconverged too, find theirs already solved.
  Morph morph = failingShearMorph(5);
  const std::vector<Frame> frames = allFrames(morph);
  CHECK(frames[1].work.iterations == 13 * 4);
  CHECK(frames[2].work.iterations == 13);
  CHECK(frames[3].work.iterations == 13);
  for (const Frame& frame : frames)
  {
    CHECK(frame.invalidCells == 0);
  }
}

TEST_CASE("scaling and translating both inputs scales and translates the frames", "[morph]")
{
  for (const MeshPair& pair : samplePairs())
  {
    MorphOptions options;
    options.numberOfTimeSteps = 6;
    Morph reference = makeMorph(pair, options);
    const std::vector<Frame> expected = allFrames(reference);
    for (const double scale : { 1e-3, 7.0, 1e4 })
    {
      const Eigen::Vector2d offset(-3.0 * scale, 100.0);
      const Eigen::Matrix2d S = scale * Eigen::Matrix2d::Identity();
      Morph scaled = makeMorph(
        { pair.name, affine(pair.source, S, offset), affine(pair.target, S, offset), pair.cells },
        options);
      const std::vector<Frame> frames = allFrames(scaled);
      const double diagonal = boundingBoxDiagonal(scaled.source);
      for (size_t k = 0; k < frames.size(); ++k)
      {
        INFO(pair.name << ", scale " << scale << ", frame " << k);
        CHECK((frames[k].positions - affine(expected[k].positions, S, offset))
                .cwiseAbs()
                .maxCoeff() <= 1e-8 * diagonal);
        CHECK((frames[k].cellStrain - expected[k].cellStrain).cwiseAbs().maxCoeff() < 1e-8);
      }
    }
  }
}


TEST_CASE("a shape grown or shrunk by many orders of magnitude is reached at every frame",
  "[morph]")
{
  // The tolerance is a length: set by the source's size alone, a target 10^12 times larger
  // asked for more digits than a double has, and the frames near it never converged.
  for (const MeshPair& pair : samplePairs())
  {
    for (const double growth : { 1e12, 1e-12 })
    {
      MorphOptions options;
      options.numberOfTimeSteps = 6;
      Morph morph = makeMorph(
        { pair.name, pair.source, affine(pair.target, growth * Eigen::Matrix2d::Identity(),
                                   Eigen::Vector2d::Zero()),
          pair.cells },
        options);
      CHECK(morph.stepTolerance ==
        options.tolerance * std::max(boundingBoxDiagonal(morph.source), boundingBoxDiagonal(morph.target)));
      const std::vector<Frame> frames = allFrames(morph);
      for (size_t k = 0; k < frames.size(); ++k)
      {
        INFO(pair.name << ", growth " << growth << ", frame " << k);
        CHECK(frames[k].converged);
        CHECK(frames[k].invalidCells == 0);
      }
    }
  }
}
TEST_CASE("frames requested in any order equal the sequential ones and are solved once",
  "[morph]")
{
  const MeshPair pair = bentBar(16, 2, CellKind::Triangles);
  MorphOptions options;
  options.numberOfTimeSteps = 9;
  Morph sequential = makeMorph(pair, options);
  const std::vector<Frame> expected = allFrames(sequential);
  const int solves = sequential.framesSolved;
  CHECK(solves == options.numberOfTimeSteps - 2);
  allFrames(sequential);
  CHECK(sequential.framesSolved == solves);

  Morph shuffled = makeMorph(pair, options);
  std::vector<int> order = { 6, 2, 8, 0, 7, 3, 1, 5, 4 };
  for (const int k : order)
  {
    const Frame frame = morphFrame(shuffled, stepTime(shuffled, k));
    CHECK(frame.positions == expected[k].positions);
  }
  CHECK(shuffled.framesSolved == solves);

  // A time between steps is solved once from the step below it.
  const Frame between = morphFrame(shuffled, 0.3);
  CHECK(morphFrame(shuffled, 0.3).positions == between.positions);
  CHECK(shuffled.framesSolved == solves + 1);
  CHECK(countInvalidCells(between.positions, pair.cells) == 0);
}

TEST_CASE("every step's own time is that step, whatever the rounding of k / (count - 1)",
  "[morph]")
{
  const MeshPair pair = bentBar(4, 1, CellKind::Triangles);
  for (int count = 2; count <= 400; count += 1 + count / 20)
  {
    INFO(count << " time steps");
    MorphOptions options;
    options.numberOfTimeSteps = count;
    Morph morph = makeMorph(pair, options);
    for (int k = 0; k < count; ++k)
    {
      morphFrame(morph, stepTime(morph, k));
    }
    // Each step solved once, as a step: none as a time between steps.
    CHECK(morph.framesSolved == count - 2);
    CHECK(morph.offStepFrames.empty());
  }
}

TEST_CASE("blocks started without the steps before them, alone or on threads, agree with the "
          "sequential run",
  "[morph][block]")
{
  for (const MeshPair& pair : samplePairs())
  {
    MorphOptions options;
    options.numberOfTimeSteps = 21;
    Morph sequential = makeMorph(pair, options);
    const std::vector<Frame> expected = allFrames(sequential);
    const double diagonal = boundingBoxDiagonal(pair.source);
    const int last = options.numberOfTimeSteps - 1;
    for (const int blockStart : { 1, 7, 13, 19 })
    {
      INFO(pair.name << ", block from step " << blockStart);
      options.blockStartStep = blockStart;
      Morph block = makeMorph(pair, options);
      // Only the block is solved: its first step (once) and the ones after it.
      for (int k = blockStart; k < last; ++k)
      {
        const Frame frame = morphFrame(block, stepTime(block, k));
        REQUIRE(frame.converged);
        CHECK(countInvalidCells(frame.positions, pair.cells) == 0);
        // Both are minimizers to the Newton tolerance (1e-6 of the diagonal).
        CHECK((frame.positions - expected[k].positions).cwiseAbs().maxCoeff() <= 1e-5 * diagonal);
      }
      CHECK(block.framesSolved == last - blockStart);
      // Steps before the block still come from the source in order, exactly as sequentially.
      const Frame before = morphFrame(block, stepTime(block, blockStart - 1));
      CHECK(before.positions == expected[blockStart - 1].positions);
    }
    options.blockStartStep = 0;
    for (const int threads : { 2, 3, 5, 0 })
    {
      INFO(pair.name << ", " << threads << " threads");
      options.threads = threads;
      Morph threaded = makeMorph(pair, options);
      // The first request solves every step, the first block on this thread as sequentially.
      const Frame first = morphFrame(threaded, stepTime(threaded, 1));
      CHECK(first.positions == expected[1].positions);
      CHECK(threaded.framesSolved == last - 1);
      for (int k = 0; k <= last; ++k)
      {
        const Frame frame = morphFrame(threaded, stepTime(threaded, k));
        REQUIRE(frame.converged);
        CHECK(countInvalidCells(frame.positions, pair.cells) == 0);
        // Both are minimizers to the Newton tolerance (1e-6 of the diagonal).
        CHECK((frame.positions - expected[k].positions).cwiseAbs().maxCoeff() <= 1e-5 * diagonal);
      }
      CHECK(threaded.framesSolved == last - 1);
    }
  }
  MorphOptions bad;
  bad.numberOfTimeSteps = 5;
  bad.blockStartStep = 5;
  Morph morph;
  const MeshPair pair = bentBar(4, 1, CellKind::Triangles);
  const Status status = createMorph(pair.source, pair.target, pair.cells, bad, morph);
  CHECK_FALSE(status.ok);
  CHECK(status.message.find("BlockStartStep must lie in [0, NumberOfTimeSteps - 1 = 4]") == 0);
}

TEST_CASE("two threads on each factorization solve the steps in order, as sequentially",
  "[morph][block]")
{
  // 4,141 vertices, few steps: each factorization takes the two threads.
  const MeshPair pair = bentBar(100, 40, CellKind::Triangles);
  MorphOptions options;
  options.numberOfTimeSteps = 11;
  Morph sequential = makeMorph(pair, options);
  const std::vector<Frame> expected = allFrames(sequential);
  REQUIRE(sequential.workspace.factorization->threads() == 1);
  const double diagonal = boundingBoxDiagonal(pair.source);
  options.threads = 2;
  Morph threaded = makeMorph(pair, options);
  // Only the steps up to the one requested, in order (no time-parallel blocks).
  const Frame third = morphFrame(threaded, stepTime(threaded, 3));
  CHECK(threaded.framesSolved == 3);
  CHECK(threaded.workspace.factorization->threads() == 2);
  CHECK((third.positions - expected[3].positions).cwiseAbs().maxCoeff() <= 1e-5 * diagonal);
  for (int k = 0; k < options.numberOfTimeSteps; ++k)
  {
    const Frame frame = morphFrame(threaded, stepTime(threaded, k));
    REQUIRE(frame.converged);
    CHECK(countInvalidCells(frame.positions, pair.cells) == 0);
    // Only rounding differs (the factor's other summation order): both are minimizers to the
    // Newton tolerance (1e-6 of the diagonal).
    CHECK((frame.positions - expected[k].positions).cwiseAbs().maxCoeff() <= 1e-5 * diagonal);
  }
  CHECK(threaded.framesSolved == options.numberOfTimeSteps - 2);
  // With many steps per thread, time-parallel blocks instead.
  options.numberOfTimeSteps = 201;
  Morph blocks = makeMorph(pair, options);
  CHECK(blocks.workspace.factorization->threads() == 1);
}

TEST_CASE("blocks for threads cover the steps in order and balance their cost", "[morph][block]")
{
  for (const int first : { 1, 5, 40 })
  {
    for (const int count : { 1, 2, 9, 29, 299, 3000 })
    {
      for (const int blocks : { 0, 1, 2, 3, 8 })
      {
        for (const bool fresh : { false, true })
        {
          const int end = first + count;
          INFO("steps [" << first << ", " << end << "), " << blocks << " blocks, fresh " << fresh);
          const std::vector<int> starts = balancedBlockStarts(first, end, blocks, fresh);
          REQUIRE(!starts.empty());
          CHECK(starts.front() == first);
          CHECK(static_cast<int>(starts.size()) <= std::max(blocks, 1));
          CHECK(std::is_sorted(starts.begin(), starts.end()));
          CHECK(std::adjacent_find(starts.begin(), starts.end()) == starts.end());
          CHECK(starts.back() < end);
          if (blocks <= 1)
          {
            CHECK(starts.size() == 1);
          }
          // Long runs are worth splitting; a later block, starting from further away, is shorter.
          if (count >= 299 && blocks > 1)
          {
            CHECK(starts.size() > 1);
            for (size_t b = 1; b + 1 < starts.size(); ++b)
            {
              CHECK(starts[b + 1] - starts[b] <= starts[b] - starts[b - 1]);
            }
          }
        }
      }
    }
  }
}

TEST_CASE("threads solve a time-parallel block and resume an aborted request", "[morph][block]")
{
  const MeshPair pair = bentBar(16, 2, CellKind::Triangles);
  MorphOptions options;
  options.numberOfTimeSteps = 21;
  Morph sequential = makeMorph(pair, options);
  const std::vector<Frame> expected = allFrames(sequential);
  const double diagonal = boundingBoxDiagonal(pair.source);
  options.threads = 3;
  options.blockStartStep = 7;
  Morph block = makeMorph(pair, options);
  std::vector<double> fractions;
  const Frame aborted = morphFrame(block, stepTime(block, 12), [&](double fraction) {
    fractions.push_back(fraction);
    return false;
  });
  CHECK(aborted.aborted);
  // Asked before any thread starts: nothing is solved.
  CHECK(fractions == std::vector<double>{ 0.0 });
  CHECK(block.framesSolved == 0);
  // Aborted while the threads work: what they solved until then is kept, and counted once.
  fractions.clear();
  CHECK(morphFrame(block, stepTime(block, 12), [&](double fraction) {
    fractions.push_back(fraction);
    return fractions.size() < 3;
  }).aborted);
  CHECK(block.framesSolved < 20 - 7);

  fractions.clear();
  const Frame resumed = morphFrame(block, stepTime(block, 12), [&](double fraction) {
    fractions.push_back(fraction);
    return true;
  });
  REQUIRE_FALSE(resumed.aborted);
  CHECK(std::is_sorted(fractions.begin(), fractions.end()));
  CHECK(fractions.back() == 1.0);
  // The block's steps only, to the target: none before the block start.
  CHECK(block.framesSolved == 20 - 7);
  for (int k = 1; k < 7; ++k)
  {
    CHECK_FALSE(block.steps[k].has_value());
  }
  for (int k = 7; k < 20; ++k)
  {
    const Frame frame = morphFrame(block, stepTime(block, k));
    CHECK((frame.positions - expected[k].positions).cwiseAbs().maxCoeff() <= 1e-5 * diagonal);
  }

  options.threads = -1;
  Morph bad;
  const Status status = createMorph(pair.source, pair.target, pair.cells, options, bad);
  CHECK_FALSE(status.ok);
  CHECK(status.message == "NumberOfThreads must be 0 (one per core) or more, not -1");
}

TEST_CASE("progress is reported per solved frame and can abort a request", "[morph]")
{
  const MeshPair pair = bentBar(16, 2, CellKind::Triangles);
  MorphOptions options;
  options.numberOfTimeSteps = 9;
  Morph morph = makeMorph(pair, options);
  std::vector<double> fractions;
  const Frame aborted = morphFrame(morph, stepTime(morph, 7), [&](double fraction) {
    fractions.push_back(fraction);
    return fractions.size() < 4; // abort before the fourth solve
  });
  CHECK(aborted.aborted);
  CHECK(aborted.positions.rows() == 0);
  CHECK(morph.framesSolved == 3);
  CHECK(fractions == std::vector<double>{ 0.0, 1.0 / 7.0, 2.0 / 7.0, 3.0 / 7.0 });

  // The request again completes from the cached frames and equals a sequential run.
  fractions.clear();
  const Frame resumed = morphFrame(morph, stepTime(morph, 7), [&](double fraction) {
    fractions.push_back(fraction);
    return true;
  });
  CHECK_FALSE(resumed.aborted);
  CHECK(fractions.size() == 5);
  CHECK(fractions.back() == 1.0);
  Morph sequential = makeMorph(pair, options);
  CHECK(resumed.positions == allFrames(sequential)[7].positions);
}

TEST_CASE("a request can be aborted during a long solve, which is then solved again", "[morph]")
{
  // A very strong shear's middle frame takes over 20 Newton steps: progress hears of it again
  // every NewtonOptions::keepGoingInterval of them, and may abort there.
  const Grid grid = makeGrid(6, 6, 1.0, 1.0, CellKind::Mixed);
  Eigen::Matrix2d shear;
  shear << 1.0, 6.0, 0.0, 1.0;
  const MeshPair pair{ "shear", grid.points, affine(grid.points, shear, Eigen::Vector2d::Zero()),
    grid.cells };
  MorphOptions options;
  options.interpolation = Interpolation::Linear;
  options.numberOfTimeSteps = 3;
  options.reference = { 0, 6 };
  options.tolerance = 1e-9;
  Morph uninterrupted = makeMorph(pair, options);
  const Frame expected = morphFrame(uninterrupted, 0.5);
  REQUIRE(expected.converged);
  REQUIRE(expected.work.iterations > 2 * NewtonOptions::keepGoingInterval);

  Morph morph = makeMorph(pair, options);
  std::vector<double> fractions;
  const Frame aborted = morphFrame(morph, 0.5, [&](double fraction) {
    fractions.push_back(fraction);
    return fractions.size() < 3; // the frame's start, one check during its solve, then abort
  });
  CHECK(aborted.aborted);
  CHECK(aborted.positions.rows() == 0);
  CHECK(morph.framesSolved == 0);
  CHECK(fractions == std::vector<double>{ 0.0, 0.0, 0.0 });

  // Nothing of the solve cut short is kept: the frame is solved again, as it is uninterrupted.
  const Frame resumed = morphFrame(morph, 0.5);
  CHECK(resumed.converged);
  CHECK(morph.framesSolved == 1);
  CHECK((resumed.positions - expected.positions).norm() < morph.stepTolerance);
}

TEST_CASE("PrincipalStretch shapes do not depend on the reference points", "[morph]")
{
  for (const MeshPair& pair : { bentBar(16, 2, CellKind::Triangles),
         bentBar(8, 2, CellKind::Quads), samplePairs().back() })
  {
    MorphOptions options;
    options.interpolation = Interpolation::PrincipalStretch;
    options.numberOfTimeSteps = 5;
    options.tolerance = 1e-10;
    Morph automatic = makeMorph(pair, options);
    options.reference = { 1, static_cast<int>(pair.source.rows()) - 2 };
    Morph chosen = makeMorph(pair, options);
    REQUIRE(chosen.reference.a != automatic.reference.a);
    for (int k = 0; k < options.numberOfTimeSteps; ++k)
    {
      INFO(pair.name << ", frame " << k);
      CHECK(rigidMismatch(morphFrame(automatic, stepTime(automatic, k)).positions,
              morphFrame(chosen, stepTime(chosen, k)).positions) <
        1e-7 * boundingBoxDiagonal(pair.source));
    }
  }
}

TEST_CASE("Modified depends on the reference axis (documented), PrincipalStretch does not",
  "[morph]")
{
  const Grid grid = makeGrid(6, 6, 1.0, 1.0, CellKind::Triangles);
  Eigen::Matrix2d shear;
  shear << 1.0, 2.0, 0.0, 1.0;
  const MeshPair pair{ "sheared square", grid.points,
    affine(grid.points, shear, Eigen::Vector2d::Zero()), grid.cells };
  for (const Interpolation mode : { Interpolation::Modified, Interpolation::PrincipalStretch })
  {
    MorphOptions options;
    options.interpolation = mode;
    options.numberOfTimeSteps = 3;
    options.tolerance = 1e-10;
    options.reference = { 0, 6 }; // A -> B along the bottom edge
    Morph alongEdge = makeMorph(pair, options);
    options.reference = { 0, 48 }; // A -> B along the diagonal, 45 degrees off
    Morph alongDiagonal = makeMorph(pair, options);
    const double mismatch = rigidMismatch(
      morphFrame(alongEdge, 0.5).positions, morphFrame(alongDiagonal, 0.5).positions);
    INFO("mode " << static_cast<int>(mode) << ", mid-frame mismatch " << mismatch);
    if (mode == Interpolation::Modified)
    {
      CHECK(mismatch > 0.02);
    }
    else
    {
      CHECK(mismatch < 1e-7);
    }
  }
}

namespace
{
/// Fraction of cells whose three strain curves never step the wrong way by more than
/// 1e-3 of the largest target strain component.
double monotoneFraction(const std::vector<Frame>& frames)
{
  const StrainField& last = frames.back().cellStrain;
  const double slack = 1e-3 * last.cwiseAbs().maxCoeff();
  int monotone = 0;
  for (Eigen::Index c = 0; c < last.rows(); ++c)
  {
    bool ok = true;
    for (int component = 0; component < 3; ++component)
    {
      const double direction = last(c, component) >= 0.0 ? 1.0 : -1.0;
      for (size_t k = 1; k < frames.size(); ++k)
      {
        const double step =
          frames[k].cellStrain(c, component) - frames[k - 1].cellStrain(c, component);
        ok = ok && direction * step >= -slack;
      }
    }
    monotone += ok ? 1 : 0;
  }
  return static_cast<double>(monotone) / last.rows();
}

/// Smallest ratio over cells and frames of a cell's area to min(source area, target area).
double smallestAreaRatio(const std::vector<Frame>& frames, const Cells& cells)
{
  double smallest = std::numeric_limits<double>::infinity();
  for (Eigen::Index c = 0; c < cells.rows(); ++c)
  {
    const double bound = std::min(signedCellArea(frames.front().positions, cells, c),
      signedCellArea(frames.back().positions, cells, c));
    for (const Frame& frame : frames)
    {
      smallest = std::min(smallest, signedCellArea(frame.positions, cells, c) / bound);
    }
  }
  return smallest;
}
} // namespace

TEST_CASE("the bent bar: monotone strains, no inversion, no squeezing", "[morph][bar]")
{
  for (const CellKind kind : { CellKind::Triangles, CellKind::Quads })
  {
    for (const auto [nx, ny] : { std::pair{ 16, 2 }, std::pair{ 32, 4 } })
    {
      const MeshPair pair = bentBar(nx, ny, kind);
      MorphOptions options;
      options.numberOfTimeSteps = 31;
      Morph morph = makeMorph(pair, options);
      const std::vector<Frame> frames = allFrames(morph);
      INFO(pair.name << (kind == CellKind::Quads ? " quads" : " triangles"));
      for (const Frame& frame : frames)
      {
        CHECK(frame.converged);
        CHECK(frame.invalidCells == 0);
      }
      CHECK(monotoneFraction(frames) >= 0.99);
      CHECK(smallestAreaRatio(frames, pair.cells) >= 0.95);

      options.method = MorphMethod::LinearVertex;
      Morph linear = makeMorph(pair, options);
      CHECK(smallestAreaRatio(allFrames(linear), pair.cells) < 0.95);
    }
  }
}

TEST_CASE("close frames start near their solution and share factorizations", "[morph][bar]")
{
  // With many frames the warm start (the cubic through the last four frames) is within the
  // tolerance of most solutions, and the factorization kept across frames preconditions the
  // steps: far fewer factorizations than frames.
  for (const CellKind kind : { CellKind::Triangles, CellKind::Quads, CellKind::Mixed })
  {
    const MeshPair pair = bentBar(48, 6, kind);
    MorphOptions options;
    options.numberOfTimeSteps = 201;
    Morph morph = makeMorph(pair, options);
    SolverWork work;
    int solved = 0;
    for (const Frame& frame : allFrames(morph))
    {
      REQUIRE(frame.converged);
      work += frame.work;
      solved += frame.time > 0.0 && frame.time < 1.0 ? 1 : 0;
    }
    INFO(pair.name << ": " << work.iterations << " Newton steps, " << work.factorizations
                   << " factorizations over " << solved << " frames");
    CHECK(work.iterations < 1.3 * solved);
    CHECK(work.factorizations < 0.2 * solved);
  }
}

TEST_CASE("a solve stopped on a predicted error is within the tolerance and saves steps", "[morph][bar]")
{
  // With 31 frames the warm start is a little above the tolerance: one Newton step gets there,
  // and the quadratic convergence seen so far tells so without the confirming step. On the
  // larger bar with a tighter tolerance, early frames end on longer steps than later ones,
  // where a convergence constant from the first frame alone is too small (1.9 times above
  // the tolerance in frame 2 before that was guarded against).
  struct Case
  {
    MeshPair pair;
    double tolerance;
  };
  for (const Case& test : { Case{ bentBar(48, 6, CellKind::Triangles), 1e-6 },
         Case{ bentBar(48, 6, CellKind::Quads), 1e-6 }, Case{ bentBar(48, 6, CellKind::Mixed), 1e-6 },
         Case{ bentBar(100, 9, CellKind::Triangles), 3e-7 } })
  {
    const MeshPair& pair = test.pair;
    MorphOptions options;
    options.numberOfTimeSteps = 31;
    options.tolerance = test.tolerance;
    int steps[2] = { 0, 0 };
    for (const bool predict : { false, true })
    {
      options.predictConvergence = predict;
      Morph morph = makeMorph(pair, options);
      for (const Frame& frame : allFrames(morph))
      {
        REQUIRE(frame.converged);
        steps[predict] += frame.work.iterations;
      }
      // Each frame solved on without prediction to a hundredth of the tolerance moves less
      // than the tolerance.
      for (int k = 1; k + 1 < options.numberOfTimeSteps; ++k)
      {
        INFO(pair.name << " frame " << k << (predict ? " with" : " without") << " prediction");
        CHECK(stepError(morph, k) < morph.stepTolerance);
      }
    }
    INFO(pair.name << ": " << steps[1] << " Newton steps with prediction, " << steps[0] << " without");
    CHECK(steps[1] < 0.85 * steps[0]);
  }
}
