// SparseCholesky on both sides of the supernodal threshold: solutions, refactorization on the
// same pattern, and refusal of matrices that are not positive definite; conjugate gradients
// preconditioned by a factorization.
#include "BlockCholesky.h"
#include "ConjugateGradient.h"
#include "HelperThread.h"
#include "SparseCholesky.h"

#include <Eigen/Cholesky>
#include <Eigen/SparseCholesky>
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

using namespace strainmorph;

namespace
{
/// Lower triangle of the 5-point Laplacian of an n by n grid plus shift times the identity.
Eigen::SparseMatrix<double> gridLaplacian(int n, double shift)
{
  std::vector<Eigen::Triplet<double>> entries;
  const auto id = [n](int i, int j) { return i * n + j; };
  for (int i = 0; i < n; ++i)
  {
    for (int j = 0; j < n; ++j)
    {
      entries.emplace_back(id(i, j), id(i, j), 4.0 + shift);
      if (i + 1 < n)
      {
        entries.emplace_back(id(i + 1, j), id(i, j), -1.0);
      }
      if (j + 1 < n)
      {
        entries.emplace_back(id(i, j + 1), id(i, j), -1.0);
      }
    }
  }
  Eigen::SparseMatrix<double> lower(n * n, n * n);
  lower.setFromTriplets(entries.begin(), entries.end());
  return lower;
}

/// Unknowns 2b and 2b + 1 as block b (the last block alone when count is odd).
std::vector<int> consecutivePairs(int count)
{
  std::vector<int> slots(count);
  for (int i = 0; i < count; ++i)
  {
    slots[i] = i;
  }
  return slots;
}

/// A smooth right-hand side of n entries, sin(1 + 0.37 i).
Eigen::VectorXd smoothRightHandSide(Eigen::Index n)
{
  Eigen::VectorXd b(n);
  for (Eigen::Index i = 0; i < n; ++i)
  {
    b(i) = std::sin(1.0 + 0.37 * static_cast<double>(i));
  }
  return b;
}

double relativeResidual(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& x,
  const Eigen::VectorXd& b)
{
  const Eigen::SparseMatrix<double> full = lower.selfadjointView<Eigen::Lower>();
  return (full * x - b).norm() / b.norm();
}

/// The solution of the system whose lower triangle is lower, by a factorization in double.
Eigen::VectorXd doubleSolution(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& b)
{
  const Eigen::SimplicialLLT<Eigen::SparseMatrix<double>, Eigen::Lower> factorization(lower);
  return factorization.solve(b);
}
} // namespace

TEST_CASE("sparse Cholesky solves and refuses what is not positive definite", "[cholesky]")
{
  // 30^2 unknowns stay simplicial; 510^2 = 260,100 are past the supernodal threshold. Each
  // either in no particular order or in pairs of consecutive unknowns.
  for (const int n : { 30, 510 })
  {
    for (const bool paired : { false, true })
    {
    INFO(n * n << " unknowns, paired " << paired);
    SparseCholesky cholesky = paired ? SparseCholesky(consecutivePairs(n * n)) : SparseCholesky();
    Eigen::SparseMatrix<double> A = gridLaplacian(n, 0.01);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n * n, -1.0, 2.0);
    REQUIRE(cholesky.factorize(A));
    INFO("backend " << cholesky.backend());
    if (n * n < SparseCholesky::supernodalThreshold)
    {
      CHECK(std::string(cholesky.backend()) == (paired ? "block-simplicial" : "eigen-simplicial"));
    }
    CHECK(relativeResidual(A, cholesky.solve(A, b), b) < 1e-10);

    // Same pattern, new values: refactorized on the analysis made first.
    A = gridLaplacian(n, 1.0);
    REQUIRE(cholesky.factorize(A));
    CHECK(relativeResidual(A, cholesky.solve(A, b), b) < 1e-10);

    // Indefinite (a negative shift larger than the smallest eigenvalue), and singular to
    // rounding (the first unknown decoupled with a pivot of 1e-30).
    CHECK_FALSE(cholesky.factorize(gridLaplacian(n, -1.0)));
    Eigen::SparseMatrix<double> singular = gridLaplacian(n, 0.0);
    singular.coeffRef(0, 0) = 1e-30;
    singular.coeffRef(1, 0) = 0.0;
    singular.coeffRef(n, 0) = 0.0;
    CHECK_FALSE(cholesky.factorize(singular));
    // And good again afterwards.
    REQUIRE(cholesky.factorize(A));
    CHECK(relativeResidual(A, cholesky.solve(A, b), b) < 1e-10);
    }
  }
}

TEST_CASE("unknowns renumbered in a fill-reducing order, and paired in 2 x 2 blocks in any way, "
          "solve the same system", "[cholesky]")
{
  // Odd counts leave a block with one unknown.
  for (const int n : { 1, 2, 7, 30 })
  {
    INFO("grid " << n);
    const Eigen::SparseMatrix<double> lower = gridLaplacian(n, 0.5);
    const std::vector<int> order = fillReducingOrder(lower);
    std::vector<int> sorted = order;
    std::sort(sorted.begin(), sorted.end());
    for (int i = 0; i < n * n; ++i)
    {
      REQUIRE(sorted[i] == i); // a permutation
    }
    // The matrix with unknown i renumbered order[i], lower triangle kept.
    std::vector<Eigen::Triplet<double>> entries;
    for (int col = 0; col < lower.outerSize(); ++col)
    {
      for (Eigen::SparseMatrix<double>::InnerIterator it(lower, col); it; ++it)
      {
        const int a = order[it.row()], b = order[it.col()];
        entries.emplace_back(std::max(a, b), std::min(a, b), it.value());
      }
    }
    Eigen::SparseMatrix<double> renumbered(n * n, n * n);
    renumbered.setFromTriplets(entries.begin(), entries.end());
    Eigen::VectorXd b(n * n), renumberedB(n * n);
    for (int i = 0; i < n * n; ++i)
    {
      b(i) = std::cos(0.3 + 1.7 * i);
      renumberedB(order[i]) = b(i);
    }
    SparseCholesky ordering;
    SparseCholesky ordered(consecutivePairs(n * n));
    REQUIRE(ordering.factorize(lower));
    REQUIRE(ordered.factorize(renumbered));
    const Eigen::VectorXd x = ordering.solve(lower, b);
    const Eigen::VectorXd renumberedX = ordered.solve(renumbered, renumberedB);
    for (int i = 0; i < n * n; ++i)
    {
      CHECK(std::abs(renumberedX(order[i]) - x(i)) <= 1e-12 * x.cwiseAbs().maxCoeff());
    }
    CHECK(relativeResidual(renumbered, renumberedX, renumberedB) < 1e-12);

    // Pairs of unknowns far apart, the blocks in reverse order, a single unknown first: the
    // same solution (only the fill differs).
    std::vector<int> scattered(n * n);
    const int blocks = (n * n + 1) / 2;
    for (int i = 0; i < n * n; ++i)
    {
      const int partner = i < blocks ? i : i - blocks;
      scattered[i] = 2 * (blocks - 1 - partner) + (i < blocks ? 1 : 0);
    }
    SparseCholesky scatteredPairs(scattered);
    REQUIRE(scatteredPairs.factorize(lower));
    const Eigen::VectorXd scatteredX = scatteredPairs.solve(lower, b);
    CHECK((scatteredX - x).cwiseAbs().maxCoeff() <= 1e-12 * x.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("the 2 x 2 block factorization solves random sparse systems paired at random",
  "[cholesky]")
{
  // Random sparse symmetric matrices, diagonally dominant (positive definite), with random
  // pairings of their unknowns into blocks (some alone); solutions against a dense LL^T.
  std::mt19937 random(7);
  for (const int n : { 1, 2, 3, 9, 40, 151 })
  {
    for (const double density : { 0.05, 0.3 })
    {
      INFO(n << " unknowns, density " << density);
      std::uniform_real_distribution<double> value(-1.0, 1.0), chance(0.0, 1.0);
      Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < n; ++i)
      {
        for (int j = 0; j < i; ++j)
        {
          dense(i, j) = dense(j, i) = chance(random) < density ? value(random) : 0.0;
        }
      }
      for (int i = 0; i < n; ++i)
      {
        dense(i, i) = 0.5 + dense.row(i).cwiseAbs().sum();
      }
      const Eigen::SparseMatrix<double> lower =
        Eigen::MatrixXd(dense.triangularView<Eigen::Lower>()).sparseView();
      // Slots 0 .. 2 blocks - 1 shuffled, as many blocks as leave about a fifth alone.
      const int blocks = std::max(1, (3 * n + 4) / 5);
      std::vector<int> slots(2 * blocks);
      std::iota(slots.begin(), slots.end(), 0);
      std::shuffle(slots.begin(), slots.end(), random);
      REQUIRE(static_cast<int>(slots.size()) >= n);
      slots.resize(n);
      const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n, -2.0, 1.0);
      const Eigen::VectorXd expected = dense.llt().solve(b);
      const double scale = expected.cwiseAbs().maxCoeff();
      // A factor in double, exact until an approximate solve rounds it in place, and one in
      // single precision; the approximate solves as close as single precision's rounding
      // allows (these matrices are well conditioned, but not so well that it would pass the
      // bound of the refined solve), the others refined to that bound.
      for (const FactorPrecision precision : { FactorPrecision::Double, FactorPrecision::Single })
      {
        const bool single = precision == FactorPrecision::Single;
        INFO("single precision " << single);
        SparseCholesky factor(slots, nullptr, precision);
        REQUIRE(factor.factorize(lower));
        CHECK((factor.solve(lower, b) - expected).cwiseAbs().maxCoeff() <=
          (single ? 1e-10 : 1e-12) * scale);
        const Eigen::VectorXd own = factor.solveApproximately(b);
        CHECK((own - expected).cwiseAbs().maxCoeff() <= 1e-5 * scale);
        CHECK((factor.solve(lower, b) - expected).cwiseAbs().maxCoeff() <= 1e-10 * scale);
        CHECK(factor.solveApproximately(b) == own); // a solve leaves the factor as it was
        const Eigen::SparseMatrix<double> stiffer = 4.0 * lower;
        REQUIRE(factor.factorize(stiffer));
        CHECK((factor.solve(stiffer, b) - 0.25 * expected).cwiseAbs().maxCoeff() <=
          (single ? 1e-10 : 1e-12) * scale);
      }
      SparseCholesky paired(slots);
      REQUIRE(paired.factorize(lower));
      // Made indefinite by one negative diagonal entry: refused.
      Eigen::SparseMatrix<double> indefinite = lower;
      indefinite.coeffRef(n / 2, n / 2) = -1.0;
      CHECK_FALSE(paired.factorize(indefinite));
      // A matrix of another size is refused, not read past the analysed pattern.
      Eigen::SparseMatrix<double> larger(n + 1, n + 1);
      larger.setIdentity();
      CHECK_FALSE(paired.factorize(larger));
    }
  }
}

TEST_CASE("a solve with the single-precision block factor is refined to double precision, "
          "however ill-conditioned the matrix", "[cholesky]")
{
  // The Laplacian of a 40 x 40 grid with free edges, shifted by epsilon: condition number
  // about 8 / epsilon, so that single precision's rounding, amplified by it, ranges from
  // negligible to as large as the solution, where refinement cannot contract and conjugate
  // gradients take over. Near singular, the factorization in single precision may also refuse
  // it (a pivot lost to rounding). (Below a shift of 1e-10, the solution in double that the
  // refined one is checked against is itself off by more than the bound.)
  const int side = 40, n = side * side;
  const Eigen::VectorXd b = smoothRightHandSide(n);
  double largestSingleError = 0.0;
  for (double epsilon = 1e-2; epsilon >= 1e-10 * (1.0 - 1e-9); epsilon /= 10.0)
  {
    INFO("shift " << epsilon);
    std::vector<Eigen::Triplet<double>> entries;
    Eigen::VectorXd diagonal = Eigen::VectorXd::Constant(n, epsilon);
    for (int i = 0; i < side; ++i)
    {
      for (int j = 0; j < side; ++j)
      {
        for (const auto& [di, dj] : { std::pair{ 1, 0 }, { 0, 1 } })
        {
          if (i + di < side && j + dj < side)
          {
            const int v = i * side + j, w = (i + di) * side + j + dj;
            entries.emplace_back(w, v, -1.0);
            diagonal(v) += 1.0;
            diagonal(w) += 1.0;
          }
        }
      }
    }
    for (int v = 0; v < n; ++v)
    {
      entries.emplace_back(v, v, diagonal(v));
    }
    Eigen::SparseMatrix<double> lower(n, n);
    lower.setFromTriplets(entries.begin(), entries.end());
    SparseCholesky paired(consecutivePairs(n), nullptr, FactorPrecision::Single);
    if (!paired.factorize(lower))
    {
      continue;
    }
    const Eigen::VectorXd expected = doubleSolution(lower, b);
    const double singleError = (paired.solveApproximately(b) - expected).norm() / expected.norm();
    const double refinedError = (paired.solve(lower, b) - expected).norm() / expected.norm();
    CAPTURE(singleError, refinedError);
    CHECK(refinedError <= 10.0 * SparseCholesky::refinedAccuracy);
    largestSingleError = std::max(largestSingleError, singleError);
  }
  CHECK(largestSingleError > 0.5); // the regime where refinement alone fails was reached
}

TEST_CASE("on two threads, the 2 x 2 block factorization solves as on one", "[cholesky]")
{
  // The x and y of each vertex of an n by n grid, coupled to each other and to the 8
  // neighbours: vertices in a fill-reducing order split along the elimination tree; in the
  // grid's own order the tree is a path, which does not split.
  for (const int n : { 20, 64, 90 })
  {
    const int vertices = n * n;
    std::vector<Eigen::Triplet<double>> entries, graph;
    const auto id = [n](int i, int j) { return i * n + j; };
    for (int i = 0; i < n; ++i)
    {
      for (int j = 0; j < n; ++j)
      {
        const int v = id(i, j);
        entries.emplace_back(2 * v, 2 * v, 9.0 + std::sin(v));
        entries.emplace_back(2 * v + 1, 2 * v + 1, 9.0 + std::cos(v));
        entries.emplace_back(2 * v + 1, 2 * v, 0.3);
        graph.emplace_back(v, v, 1.0);
        for (const auto& [di, dj] : { std::pair{ 1, -1 }, { 1, 0 }, { 1, 1 }, { 0, 1 } })
        {
          if (i + di < n && j + dj >= 0 && j + dj < n)
          {
            const int w = id(i + di, j + dj);
            for (int a = 0; a < 2; ++a)
            {
              for (int b = 0; b < 2; ++b)
              {
                entries.emplace_back(2 * std::max(v, w) + a, 2 * std::min(v, w) + b, -0.5 + 0.1 * a * b);
              }
            }
            graph.emplace_back(std::max(v, w), std::min(v, w), 1.0);
          }
        }
      }
    }
    Eigen::SparseMatrix<double> lower(2 * vertices, 2 * vertices), vertexGraph(vertices, vertices);
    lower.setFromTriplets(entries.begin(), entries.end());
    vertexGraph.setFromTriplets(graph.begin(), graph.end());
    const std::vector<int> position = fillReducingOrder(vertexGraph);
    std::vector<int> ordered(2 * vertices), natural(2 * vertices);
    for (int v = 0; v < vertices; ++v)
    {
      for (int c = 0; c < 2; ++c)
      {
        ordered[2 * v + c] = 2 * position[v] + c;
        natural[2 * v + c] = 2 * v + c;
      }
    }
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(2 * vertices, -1.0, 2.0).array().sin();
    HelperThread helper;
    for (const double shift : { 0.0, 1.5 })
    {
      for (const FactorPrecision precision : { FactorPrecision::Single, FactorPrecision::Double })
      {
        const bool single = precision == FactorPrecision::Single;
        INFO("grid " << n << ", diagonal shifted by " << shift << ", single precision " << single);
        Eigen::SparseMatrix<double> shifted = lower;
        for (int i = 0; i < 2 * vertices; ++i)
        {
          shifted.coeffRef(i, i) += shift;
        }
        BlockCholesky one(ordered, nullptr, precision), two(ordered, &helper, precision),
          path(natural, &helper, precision);
        REQUIRE(one.factorize(shifted, 1e-13));
        REQUIRE(two.factorize(shifted, 1e-13));
        REQUIRE(path.factorize(shifted, 1e-13));
        CHECK(two.usesTwoThreads() == (vertices >= BlockCholesky::twoThreadBlocks));
        CHECK_FALSE(path.usesTwoThreads());
        CHECK(two.storesSinglePrecision() == single);
        // The solution by Eigen's factorization, which each factor's solve is as close to as
        // its rounding allows, as is the factor's on one thread to the others'.
        const double bound = single ? 1e-6 : 1e-12;
        const Eigen::VectorXd x = doubleSolution(shifted, b);
        const Eigen::VectorXd onOne = one.solve(b);
        CHECK((onOne - x).cwiseAbs().maxCoeff() <= bound * x.cwiseAbs().maxCoeff());
        for (BlockCholesky* factor : { &two, &path })
        {
          CHECK(
            (factor->solve(b) - onOne).cwiseAbs().maxCoeff() <= bound * x.cwiseAbs().maxCoeff());
        }
        CHECK(relativeResidual(shifted, onOne, b) < (single ? 1e-6 : 1e-12));
        for (BlockCholesky* factor : { &one, &two, &path })
        {
          CHECK((factor->solveApproximately(b) - x).cwiseAbs().maxCoeff() <=
            1e-5 * x.cwiseAbs().maxCoeff());
        }
        // Refactorized on the same pattern after the split: still the same solutions.
        REQUIRE(two.factorize(shifted, 1e-13));
        CHECK((two.solve(b) - onOne).cwiseAbs().maxCoeff() <= bound * x.cwiseAbs().maxCoeff());
      }
    }
    // A negative pivot anywhere (in either thread's part or in the shared blocks) is refused.
    BlockCholesky two(ordered, &helper);
    REQUIRE(two.factorize(lower, 1e-13));
    for (int v = 0; v < vertices; v += vertices / 7)
    {
      INFO("grid " << n << ", vertex " << v << " made indefinite");
      Eigen::SparseMatrix<double> indefinite = lower;
      indefinite.coeffRef(2 * v + 1, 2 * v + 1) = -1.0;
      CHECK_FALSE(two.factorize(indefinite, 1e-13));
    }
    // And, on two threads, one unknown of each part and of the shared blocks for certain.
    const std::vector<int> parts = two.unknownParts();
    REQUIRE(parts.empty() == (vertices < BlockCholesky::twoThreadBlocks));
    for (int part = 0; !parts.empty() && part < 3; ++part)
    {
      INFO("grid " << n << ", an unknown of part " << part << " made indefinite");
      const auto unknown = std::find(parts.begin(), parts.end(), part);
      REQUIRE(unknown != parts.end());
      const int i = static_cast<int>(unknown - parts.begin());
      Eigen::SparseMatrix<double> indefinite = lower;
      indefinite.coeffRef(i, i) = -1.0;
      CHECK_FALSE(two.factorize(indefinite, 1e-13));
    }
    REQUIRE(two.factorize(lower, 1e-13));
    CHECK(relativeResidual(lower, two.solve(b), b) < (two.storesSinglePrecision() ? 1e-6 : 1e-12));
  }
}

TEST_CASE("conjugate gradients preconditioned by a nearby factorization", "[cholesky][cg]")
{
  for (const int n : { 5, 20 })
  {
    for (const double shift : { 0.01, 1.0, 10.0 })
    {
      INFO("grid " << n << ", shift " << shift);
      const Eigen::SparseMatrix<double> lower = gridLaplacian(n, shift);
      const Eigen::VectorXd b = smoothRightHandSide(n * n);
      SparseCholesky exact;
      REQUIRE(exact.factorize(lower));
      const Eigen::VectorXd expected = exact.solve(lower, b);
      ConjugateGradientOptions options;
      options.relativeTolerance = 1e-8;
      Eigen::VectorXd x;

      // Its own factorization: the first iterate is the solution.
      ConjugateGradientResult result = solveConjugateGradient(lower, exact, b, options, x);
      CHECK(result.converged);
      CHECK(result.iterations == 1);
      CHECK((x - expected).norm() <= 1e-10 * expected.norm());

      // A factorization of a matrix 30 % off in its shift: a few iterations, to the tolerance.
      SparseCholesky nearby;
      REQUIRE(nearby.factorize(gridLaplacian(n, 1.3 * shift)));
      options.maximumIterations = 50;
      result = solveConjugateGradient(lower, nearby, b, options, x);
      CHECK(result.converged);
      CHECK(result.iterations > 1);
      CHECK(result.errorEstimate <= 1e-8 * x.norm());
      CHECK((x - expected).norm() <= 1e-6 * expected.norm());
      CHECK(relativeResidual(lower, x, b) < 1e-6);

      // A budget too small is reported, with the last iterate.
      options.maximumIterations = 1;
      result = solveConjugateGradient(lower, nearby, b, options, x);
      CHECK_FALSE(result.converged);
      CHECK(result.iterations == 1);

      // A right-hand side below the absolute floor: one step along the preconditioner's
      // solution z, of the length A's curvature along it gives, and no iteration.
      options.absoluteTolerance = 1.0;
      const Eigen::VectorXd small = 1e-12 * b;
      result = solveConjugateGradient(lower, nearby, small, options, x);
      CHECK(result.converged);
      CHECK(result.iterations == 0);
      const Eigen::VectorXd z = nearby.solveApproximately(small);
      const Eigen::VectorXd Az = lower.selfadjointView<Eigen::Lower>() * z;
      const Eigen::VectorXd step = (small.dot(z) / z.dot(Az)) * z;
      CHECK((x - step).norm() <= 1e-12 * step.norm());
      CHECK(result.errorEstimate == Approx(std::max(z.norm(), step.norm())).epsilon(1e-12));
    }
  }
  // A preconditioner stiffer than A (the factorization of a matrix with 30 times A's shift, as
  // an older tangent can be where A has softened since): M^-1 r at the returned iterate is far
  // below its true error, and the estimate (the longer of it and the last step) is not.
  for (const int n : { 10, 20 })
  {
    INFO("grid " << n);
    const Eigen::SparseMatrix<double> lower = gridLaplacian(n, 1.0);
    SparseCholesky stiffer;
    REQUIRE(stiffer.factorize(gridLaplacian(n, 30.0)));
    SparseCholesky exact;
    REQUIRE(exact.factorize(lower));
    const Eigen::VectorXd b = smoothRightHandSide(n * n);
    ConjugateGradientOptions options;
    options.relativeTolerance = 1e-3;
    options.maximumIterations = 100;
    Eigen::VectorXd x;
    const ConjugateGradientResult result = solveConjugateGradient(lower, stiffer, b, options, x);
    REQUIRE(result.converged);
    const Eigen::VectorXd residual = b - lower.selfadjointView<Eigen::Lower>() * x;
    const double trueError = (exact.solve(lower, b) - x).norm();
    const double residualEstimate = stiffer.solveApproximately(residual).norm();
    CAPTURE(trueError, residualEstimate, result.errorEstimate);
    CHECK(residualEstimate < 0.2 * trueError);
    CHECK(result.errorEstimate > trueError);
    CHECK(trueError < options.relativeTolerance * x.norm());
  }
  // A stop the caller predicts: iterations go on past the usual tolerance until the estimate
  // plus the predicted error of the step is below the finish tolerance, unless that predicted
  // error alone takes half of it (or nothing is known of the convergence).
  {
    const Eigen::SparseMatrix<double> lower = gridLaplacian(20, 0.01);
    SparseCholesky nearby;
    REQUIRE(nearby.factorize(gridLaplacian(20, 0.013)));
    const Eigen::VectorXd b = smoothRightHandSide(400);
    ConjugateGradientOptions usual;
    usual.relativeTolerance = 1e-2;
    usual.maximumIterations = 50;
    Eigen::VectorXd x;
    const ConjugateGradientResult plain = solveConjugateGradient(lower, nearby, b, usual, x);
    REQUIRE(plain.converged);
    const double norm = x.norm();
    ConjugateGradientOptions finishing = usual;
    finishing.finishTolerance = 0.1 * plain.errorEstimate;
    // Seen on a step 10 times as long: the predicted error is constant |x|^2.
    finishing.finishModel.record(10.0 * norm, 2.0 * finishing.finishTolerance);
    REQUIRE(finishing.finishModel.errorAfter(norm) ==
      Approx(0.02 * finishing.finishTolerance).epsilon(1e-12));
    ConjugateGradientResult result = solveConjugateGradient(lower, nearby, b, finishing, x);
    CHECK(result.converged);
    CHECK(result.iterations > plain.iterations);
    CHECK(result.errorEstimate + finishing.finishModel.errorAfter(x.norm()) <
      finishing.finishTolerance);
    ConjugateGradientOptions hopeless = usual;
    hopeless.finishTolerance = finishing.finishTolerance;
    hopeless.finishModel.record(norm, 0.6 * finishing.finishTolerance);
    for (const ConjugateGradientOptions& out : { hopeless, usual })
    {
      result = solveConjugateGradient(lower, nearby, b, out, x);
      CHECK(result.converged);
      CHECK(result.iterations == plain.iterations);
    }
  }
  // Negative curvature: the Laplacian shifted below zero is indefinite.
  const Eigen::SparseMatrix<double> indefinite = gridLaplacian(8, -4.0);
  SparseCholesky positive;
  REQUIRE(positive.factorize(gridLaplacian(8, 1.0)));
  ConjugateGradientOptions options;
  options.maximumIterations = 100;
  options.relativeTolerance = 1e-12;
  Eigen::VectorXd b = Eigen::VectorXd::Ones(64);
  Eigen::VectorXd x;
  const ConjugateGradientResult result = solveConjugateGradient(indefinite, positive, b, options, x);
  CHECK(result.negativeCurvature);
  CHECK_FALSE(result.converged);
}
