// SparseCholesky on both sides of the supernodal threshold: solutions, refactorization on the
// same pattern, and refusal of matrices that are not positive definite.
#include "SparseCholesky.h"

#include <catch2/catch.hpp>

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

double relativeResidual(const Eigen::SparseMatrix<double>& lower, const Eigen::VectorXd& x,
  const Eigen::VectorXd& b)
{
  const Eigen::SparseMatrix<double> full = lower.selfadjointView<Eigen::Lower>();
  return (full * x - b).norm() / b.norm();
}
} // namespace

TEST_CASE("sparse Cholesky solves and refuses what is not positive definite", "[cholesky]")
{
  // 30^2 unknowns stay simplicial; 240^2 = 57,600 are past the supernodal threshold.
  for (const int n : { 30, 240 })
  {
    INFO(n * n << " unknowns");
    SparseCholesky cholesky;
    Eigen::SparseMatrix<double> A = gridLaplacian(n, 0.01);
    const Eigen::VectorXd b = Eigen::VectorXd::LinSpaced(n * n, -1.0, 2.0);
    REQUIRE(cholesky.factorize(A));
    INFO("backend " << cholesky.backend());
    if (n * n < SparseCholesky::supernodalThreshold)
    {
      CHECK(std::string(cholesky.backend()) == "eigen-simplicial");
    }
    CHECK(relativeResidual(A, cholesky.solve(b), b) < 1e-10);

    // Same pattern, new values: refactorized on the analysis made first.
    A = gridLaplacian(n, 1.0);
    REQUIRE(cholesky.factorize(A));
    CHECK(relativeResidual(A, cholesky.solve(b), b) < 1e-10);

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
    CHECK(relativeResidual(A, cholesky.solve(b), b) < 1e-10);
  }
}
