// Newton-Raphson (Eq. 11): convergence rate, fallback on indefinite tangents, validity.
#include "Interpolation.h"
#include "NewtonSolver.h"
#include "RigidMotion.h"
#include "TestMeshes.h"

#include <catch2/catch.hpp>

#include <limits>

using namespace strainmorph;
using namespace strainmorph::test;

namespace
{
/// The bar problem at time t in its rigid-normalized frame, reference points A = 0, B = nx.
struct BarProblem
{
  ReferenceGeometry geometry;
  StrainField targetStrain;
  Points source;
  Points target;
  std::vector<int> fixedDofs;
};

BarProblem barProblem(const MeshPair& pair, int b)
{
  BarProblem problem;
  const ReferencePoints reference{ 0, b };
  problem.source = toFrame(pair.source, rigidFrame(pair.source, reference));
  problem.target = toFrame(pair.target, rigidFrame(pair.target, reference));
  problem.geometry = buildReferenceGeometry(problem.source, pair.cells);
  problem.targetStrain = quadratureStrains(problem.geometry, problem.target);
  problem.fixedDofs = { 0, 1, 2 * b + 1 };
  return problem;
}
} // namespace

TEST_CASE("Newton converges quadratically near the solution", "[newton]")
{
  for (const CellKind kind : { CellKind::Triangles, CellKind::Quads })
  {
    const MeshPair pair = bentBar(16, 2, kind);
    const BarProblem problem = barProblem(pair, 16);
    const StrainField strain =
      interpolateStrains(Interpolation::Modified, problem.targetStrain, 0.5);
    const StrainTarget target{ &problem.geometry, &strain, 1.0 };
    NewtonWorkspace workspace =
      makeNewtonWorkspace(pair.cells, pair.source.rows(), problem.fixedDofs);
    NewtonOptions options;
    options.stepTolerance = 1e-13;
    options.reuseFactorization = false; // plain Newton: a fresh tangent at every step
    // The midway shape of the linear blend is a rough start; the tail shows the rate.
    Points V = 0.5 * (problem.source + problem.target);
    REQUIRE(countInvalidCells(V, pair.cells) == 0);
    const NewtonResult result = solveNewton(target, options, workspace, V);
    REQUIRE(result.status == NewtonStatus::Converged);
    const std::vector<double>& steps = result.stepNorms;
    REQUIRE(steps.size() >= 4);
    INFO("step norms: " << Catch::Detail::stringify(steps));
    // Quadratic: |d_{k+1}| <= C |d_k|^2 over the last steps above rounding level.
    int quadraticSteps = 0;
    for (size_t k = 0; k + 1 < steps.size(); ++k)
    {
      if (steps[k] < 1e-1 && steps[k + 1] > 1e-12)
      {
        CHECK(steps[k + 1] <= 10.0 * steps[k] * steps[k]);
        ++quadraticSteps;
      }
    }
    CHECK(quadraticSteps >= 1);
    CHECK(countInvalidCells(V, pair.cells) == 0);
  }
}

TEST_CASE("Newton falls back to a projected tangent and never inverts a cell", "[newton]")
{
  // Strong simple shears of a square, asked for in one jump from the undeformed state: the exact
  // tangent is indefinite there, and the straight way to the target folds cells.
  const Grid grid = makeGrid(6, 6, 1.0, 1.0, CellKind::Triangles);
  const ReferenceGeometry geometry = buildReferenceGeometry(grid.points, grid.cells);
  for (const double amount : { 0.5, 1.0, 2.5 })
  {
    Eigen::Matrix2d shear;
    shear << 1.0, amount, 0.0, 1.0;
    const Points target = affine(grid.points, shear, Eigen::Vector2d::Zero());
    const StrainField strain = quadratureStrains(geometry, target);
    const StrainTarget problem{ &geometry, &strain, 1.0 };
    NewtonWorkspace workspace = makeNewtonWorkspace(grid.cells, grid.points.rows(), { 0, 1, 13 });
    NewtonOptions options;
    options.stepTolerance = 1e-10;
    Points V = grid.points;
    const DofMap& dofs = workspace.dofs;
    const double initial = evaluateObjective(problem, V, dofs, nullptr);
    const NewtonResult result = solveNewton(problem, options, workspace, V);
    INFO("shear " << amount << ", status " << static_cast<int>(result.status));
    CHECK(result.projectedIterations > 0);
    CHECK(countInvalidCells(V, grid.cells) == 0);
    CHECK(result.residual < initial);
    CHECK(result.residual == Approx(evaluateObjective(problem, V, dofs, nullptr)));
    if (result.status == NewtonStatus::Converged)
    {
      // The minimizer is the target up to the rigid motion fixed by dofs 0, 1 and 13 (vertex 6
      // on the x axis), which the shear leaves alone: the target itself.
      CHECK((V - target).cwiseAbs().maxCoeff() < 1e-8);
    }
  }
}

TEST_CASE("a solve that took projected steps ends on a step below the tolerance", "[newton]")
{
  // The predicted stop assumes Newton's quadratic convergence, which an indefinite tangent
  // breaks: such solves confirm their end with a step below the tolerance.
  int projectedSolves = 0;
  for (const int n : { 6, 10 })
  {
    const Grid grid = makeGrid(n, n, 1.0, 1.0, CellKind::Triangles);
    const ReferenceGeometry geometry = buildReferenceGeometry(grid.points, grid.cells);
    NewtonWorkspace workspace =
      makeNewtonWorkspace(grid.cells, grid.points.rows(), { 0, 1, 2 * n + 1 });
    for (const double amount : { 0.5, 1.0, 1.5, 2.5 })
    {
      for (const double tolerance : { 1e-4, 1e-6, 1e-8 })
      {
        Eigen::Matrix2d shear;
        shear << 1.0, amount, 0.0, 1.0;
        const Points target = affine(grid.points, shear, Eigen::Vector2d::Zero());
        const StrainField strain = quadratureStrains(geometry, target);
        NewtonOptions options;
        options.stepTolerance = tolerance;
        Points V = grid.points;
        const NewtonResult result = solveNewton({ &geometry, &strain, 1.0 }, options, workspace, V);
        if (result.status == NewtonStatus::Converged && result.projectedIterations > 0)
        {
          ++projectedSolves;
          INFO(n << " x " << n << ", shear " << amount << ", tolerance " << tolerance);
          CHECK(result.stepNorms.back() < tolerance);
        }
      }
    }
  }
  CHECK(projectedSolves >= 6);
}

namespace
{
/// Runs 20 nearby solves on the 24 x 3 bar of each cell kind (as the frames of a morph, each
/// from the last solution) with plain and with other options side by side; check(pair, plain
/// result, other result, plain positions, other positions) after each. Both must converge.
template <class Check>
void solveBesidePlain(const NewtonOptions& plain, const NewtonOptions& other, Check check)
{
  for (const CellKind kind : { CellKind::Triangles, CellKind::Quads, CellKind::Mixed })
  {
    const MeshPair pair = bentBar(24, 3, kind);
    const BarProblem problem = barProblem(pair, 24);
    NewtonWorkspace plainWorkspace =
      makeNewtonWorkspace(pair.cells, pair.source.rows(), problem.fixedDofs);
    NewtonWorkspace otherWorkspace =
      makeNewtonWorkspace(pair.cells, pair.source.rows(), problem.fixedDofs);
    Points plainV = problem.source;
    Points otherV = problem.source;
    for (int k = 1; k <= 20; ++k)
    {
      const StrainField strain =
        interpolateStrains(Interpolation::Modified, problem.targetStrain, k / 20.0);
      const StrainTarget target{ &problem.geometry, &strain, 1.0 };
      const NewtonResult a = solveNewton(target, plain, plainWorkspace, plainV);
      const NewtonResult b = solveNewton(target, other, otherWorkspace, otherV);
      INFO(pair.name << ", solve " << k);
      REQUIRE(a.status == NewtonStatus::Converged);
      REQUIRE(b.status == NewtonStatus::Converged);
      check(pair, a, b, plainV, otherV);
    }
  }
}
} // namespace

TEST_CASE("reusing a factorization across the steps of a solve reaches the same minimizers",
  "[newton]")
{
  NewtonOptions plain;
  plain.stepTolerance = 1e-10;
  plain.reuseFactorization = false;
  NewtonOptions reusing = plain;
  reusing.reuseFactorization = true;
  int iterations = 0;
  int factorizations = 0;
  solveBesidePlain(plain, reusing,
    [&](const MeshPair& pair, const NewtonResult& a, const NewtonResult& b, const Points& plainV,
      const Points& reusingV) {
      CHECK(a.factorizations == a.iterations);
      CHECK(b.factorizations <= b.iterations);
      CHECK((plainV - reusingV).cwiseAbs().maxCoeff() < 1e-8);
      CHECK(countInvalidCells(reusingV, pair.cells) == 0);
      iterations += b.iterations;
      factorizations += b.factorizations;
    });
  // Many steps reuse a factorization.
  CHECK(factorizations < 0.75 * iterations);
}

TEST_CASE("a step on a fresh factorization stops a solve as plain Newton's does", "[newton]")
{
  // Conjugate gradients that may take no iteration and must be exact converge only on a step
  // far below the tolerance: every other step tries the kept factorization, gives up and
  // factorizes, and is then the plain Newton step. The abandoned attempt's error estimate must
  // not hold back the predicted stop.
  NewtonOptions plain;
  plain.stepTolerance = 1e-6;
  plain.reuseFactorization = false;
  NewtonOptions abandoning = plain;
  abandoning.reuseFactorization = true;
  abandoning.iterativeTolerance = 0.0;
  abandoning.maximumIterativeSteps = 0;
  int predictedStops = 0;
  solveBesidePlain(plain, abandoning,
    [&](const MeshPair&, const NewtonResult& a, const NewtonResult& b, const Points& plainV,
      const Points& abandoningV) {
      CHECK(b.iterations == a.iterations);
      CHECK((plainV - abandoningV).norm() < plain.stepTolerance);
      predictedStops += a.stepNorms.back() >= plain.stepTolerance ? 1 : 0;
    });
  // The case at issue occurs: solves that end on a step above the tolerance.
  CHECK(predictedStops > 0);
}

TEST_CASE("a predicted stop on too small a convergence constant is not taken", "[newton]")
{
  // The constant is kept across solves and can be far too small for a later one: the stop it
  // predicts must be confirmed. Each solve here starts from the last one's minimizer with a
  // model that predicts almost no error after any step.
  for (const CellKind kind : { CellKind::Triangles, CellKind::Quads })
  {
    const MeshPair pair = bentBar(24, 3, kind);
    const BarProblem problem = barProblem(pair, 24);
    NewtonWorkspace workspace =
      makeNewtonWorkspace(pair.cells, pair.source.rows(), problem.fixedDofs);
    NewtonOptions options;
    options.stepTolerance = 1e-7;
    NewtonOptions exact = options;
    exact.stepTolerance = 1e-3 * options.stepTolerance;
    exact.predictConvergence = false;
    Points V = problem.source;
    int unconfirmedStops = 0;
    for (int k = 1; k <= 10; ++k)
    {
      const StrainField strain =
        interpolateStrains(Interpolation::Modified, problem.targetStrain, k / 10.0);
      const StrainTarget target{ &problem.geometry, &strain, 1.0 };
      workspace.convergence = ConvergenceModel();
      workspace.convergence.record(1.0, 1e-12);
      const NewtonResult result = solveNewton(target, options, workspace, V);
      INFO(pair.name << ", solve " << k << ", steps "
                     << Catch::Detail::stringify(result.stepNorms));
      REQUIRE(result.status == NewtonStatus::Converged);
      // The first step was predicted to end the solve, and was not allowed to.
      unconfirmedStops += result.stepNorms.front() >= options.stepTolerance &&
          result.stepNorms.size() > 1 ? 1 : 0;
      Points refined = V;
      REQUIRE(solveNewton(target, exact, workspace, refined).status == NewtonStatus::Converged);
      CHECK((refined - V).norm() < options.stepTolerance);
    }
    CHECK(unconfirmedStops >= 5);
  }
}

TEST_CASE("the convergence model predicts quadratic errors near its scale, and the contraction "
          "seen there far below it", "[newton]")
{
  ConvergenceModel model;
  CHECK_FALSE(model.known());
  CHECK(model.errorAfter(1e-3) == std::numeric_limits<double>::infinity());
  model.record(1.0, 0.01); // constant 0.01 at scale 1
  model.record(0.5, 0.0005); // constant 0.002: the largest stays
  REQUIRE(model.known());
  CHECK(model.constant == Approx(0.01));
  CHECK(model.scale == 0.5);
  const double lowest = 0.5 / ConvergenceModel::quadraticRange;
  for (const double s : { 2.0, 0.5, 0.1, lowest })
  {
    CHECK(model.errorAfter(s) == Approx(0.01 * s * s));
  }
  for (const double s : { 0.8 * lowest, 1e-6 })
  {
    CHECK(model.errorAfter(s) == Approx(0.01 * s * 0.5));
  }
}

TEST_CASE("the path's slope at either end predicts the solutions next to it to second order",
  "[newton]")
{
  // x(t0 + h) = x(t0) + h x'(t0) + O(h^2): halving h quarters what the line misses, and the
  // line misses a small part of the change.
  for (const CellKind kind : { CellKind::Triangles, CellKind::Quads, CellKind::Mixed })
  {
    for (const int nx : { 16, 40 })
    {
      const MeshPair pair = bentBar(nx, nx / 8, kind);
      const BarProblem problem = barProblem(pair, nx);
      for (const Interpolation mode : { Interpolation::PrincipalStretch, Interpolation::Modified })
      {
        for (const double end : { 0.0, 1.0 })
        {
          const double direction = end == 0.0 ? 1.0 : -1.0;
          const Points& atEnd = end == 0.0 ? problem.source : problem.target;
          auto targetAt = [&](double t) {
            return interpolateStrains(mode, problem.targetStrain, t);
          };
          const StrainField here = targetAt(end);
          const StrainField ahead = targetAt(end + direction * 1e-6);
          NewtonWorkspace workspace =
            makeNewtonWorkspace(pair.cells, pair.source.rows(), problem.fixedDofs);
          Points slope;
          REQUIRE(pathSlope({ &problem.geometry, &here, shearWeight(mode) },
            { &problem.geometry, &ahead, shearWeight(mode) }, direction * 1e-6, workspace, atEnd,
            slope));
          REQUIRE(slope.rows() == atEnd.rows());
          CHECK(slope.row(0).norm() == 0.0); // A, and B's y: the fixed dofs
          CHECK(slope(nx, 1) == 0.0);
          double missed[2];
          for (int level = 0; level < 2; ++level)
          {
            const double h = direction * (level == 0 ? 0.02 : 0.01);
            const StrainField strain = targetAt(end + h);
            NewtonOptions options;
            options.stepTolerance = 1e-12;
            options.predictConvergence = false;
            Points V = atEnd;
            const NewtonResult result =
              solveNewton({ &problem.geometry, &strain, shearWeight(mode) }, options, workspace, V);
            REQUIRE(result.status == NewtonStatus::Converged);
            missed[level] = (V - atEnd - h * slope).norm();
            INFO(pair.name << ", end " << end << ", h " << h);
            CHECK(missed[level] < 0.05 * (V - atEnd).norm());
          }
          INFO(pair.name << ", end " << end << ": misses " << missed[0] << " and " << missed[1]);
          CHECK(missed[1] < 0.3 * missed[0]);
          CHECK(missed[1] > 0.2 * missed[0]);
        }
      }
    }
  }
}
