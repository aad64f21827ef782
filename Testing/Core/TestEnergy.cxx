// The objective W (Eq. 4), its gradient (Eq. 9) and tangent (Eq. 10) against finite differences.
#include "Energy.h"
#include "Interpolation.h"
#include "Strain.h"
#include "TestMeshes.h"

#include <catch2/catch.hpp>

#include "SymmetricEigen.h"

#include <Eigen/Eigenvalues>

#include <algorithm>
#include <cmath>
#include <random>

using namespace strainmorph;
using namespace strainmorph::test;

namespace
{
/// A random configuration near an affine image of X, and a random target strain field.
struct Problem
{
  ReferenceGeometry geometry;
  StrainField strain;
  Points V;
};

Problem randomProblem(const Grid& grid, double scale, std::mt19937& random)
{
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  Problem problem;
  const Points X = scale * grid.points;
  problem.geometry = buildReferenceGeometry(X, grid.cells);
  Eigen::Matrix2d A;
  A << 1.2, 0.3, -0.1, 0.9;
  problem.V = affine(X, A, Eigen::Vector2d::Zero());
  const double h = 0.05 * scale * boundingBoxDiagonal(grid.points) / std::sqrt(grid.points.rows());
  for (Eigen::Index i = 0; i < problem.V.size(); ++i)
  {
    problem.V.data()[i] += h * unit(random);
  }
  problem.strain.resize(static_cast<Eigen::Index>(problem.geometry.points.size()), 3);
  for (Eigen::Index i = 0; i < problem.strain.size(); ++i)
  {
    problem.strain.data()[i] = 0.4 * unit(random);
  }
  return problem;
}

Eigen::MatrixXd denseTangent(const TangentPattern& pattern)
{
  const Eigen::MatrixXd lower = Eigen::MatrixXd(pattern.matrix);
  Eigen::MatrixXd full = lower + lower.transpose();
  full.diagonal() = lower.diagonal();
  return full;
}
} // namespace

namespace
{
/// The gradient and exact tangent of target at V against central differences of step h.
void checkAgainstCentralDifferences(
  const StrainTarget& target, const Points& V, const DofMap& dofs, TangentPattern& pattern, double h)
{
  Eigen::VectorXd gradient;
  evaluateObjective(target, V, dofs, &gradient, TangentKind::Exact, &pattern);
  const Eigen::MatrixXd tangent = denseTangent(pattern);
  Eigen::VectorXd fdGradient(dofs.freeCount);
  Eigen::MatrixXd fdTangent(dofs.freeCount, dofs.freeCount);
  for (size_t d = 0; d < dofs.reduced.size(); ++d)
  {
    const int r = dofs.reduced[d];
    if (r < 0)
    {
      continue;
    }
    Points plus = V, minus = V;
    plus.data()[d] += h;
    minus.data()[d] -= h;
    Eigen::VectorXd gPlus, gMinus;
    const double wPlus = evaluateObjective(target, plus, dofs, &gPlus);
    const double wMinus = evaluateObjective(target, minus, dofs, &gMinus);
    fdGradient(r) = (wPlus - wMinus) / (2.0 * h);
    fdTangent.col(r) = (gPlus - gMinus) / (2.0 * h);
  }
  CHECK((gradient - fdGradient).norm() <= 1e-6 * gradient.norm());
  CHECK((tangent - fdTangent).norm() <= 1e-6 * tangent.norm());
}
} // namespace

TEST_CASE("gradient and exact tangent match central differences on many meshes", "[energy]")
{
  std::mt19937 random(11);
  for (const Grid& grid : sampleGrids())
  {
    for (const double scale : { 1e-2, 1.0, 50.0 })
    {
      for (const double shear : { 1.0, 0.5 })
      {
        Problem problem = randomProblem(grid, scale, random);
        const StrainTarget target{ &problem.geometry, &problem.strain, shear };
        const DofMap dofs = makeDofMap(problem.V.rows(), { 0, 1, 3 });
        TangentPattern pattern = analyseTangentPattern(grid.cells, dofs);
        INFO("cells " << grid.cells.rows() << ", scale " << scale << ", shear weight " << shear);
        checkAgainstCentralDifferences(target, problem.V, dofs, pattern, 1e-6 * scale);
      }
    }
  }
}

TEST_CASE("the corner-area barrier: smooth, infinite at the bound, absent clear of it", "[energy]")
{
  std::mt19937 random(13);
  for (const Grid& grid : sampleGrids())
  {
    for (const double scale : { 1e-2, 1.0, 50.0 })
    {
      Problem problem = randomProblem(grid, scale, random);
      const DofMap dofs = makeDofMap(problem.V.rows(), { 0, 1, 3 });
      TangentPattern pattern = analyseTangentPattern(grid.cells, dofs);
      Eigen::VectorXd currentCorners(grid.cells.rows());
      for (Eigen::Index c = 0; c < grid.cells.rows(); ++c)
      {
        currentCorners(c) = minCornerArea(problem.V, grid.cells, c);
      }
      INFO("cells " << grid.cells.rows() << ", scale " << scale);
      // Bounds at half the current smallest corners: every cell's smallest corner, and some
      // of its others, inside the barrier zone.
      const Eigen::VectorXd near = 0.5 * currentCorners;
      const StrainTarget plain{ &problem.geometry, &problem.strain, 1.0 };
      const StrainTarget barrier{ &problem.geometry, &problem.strain, 1.0, &near, 10.0 };
      CHECK(evaluateObjective(barrier, problem.V, dofs, nullptr) >
        evaluateObjective(plain, problem.V, dofs, nullptr));
      checkAgainstCentralDifferences(barrier, problem.V, dofs, pattern, 1e-6 * scale);
      // Bounds at the current corners: infinite.
      const StrainTarget atBound{ &problem.geometry, &problem.strain, 1.0, &currentCorners, 10.0 };
      CHECK(std::isinf(evaluateObjective(atBound, problem.V, dofs, nullptr)));
      // Bounds far below: W exactly, with its gradient.
      const Eigen::VectorXd far = 1e-3 * currentCorners;
      const StrainTarget clear{ &problem.geometry, &problem.strain, 1.0, &far, 10.0 };
      Eigen::VectorXd plainGradient, clearGradient;
      CHECK(evaluateObjective(clear, problem.V, dofs, &clearGradient) ==
        evaluateObjective(plain, problem.V, dofs, &plainGradient));
      CHECK(clearGradient == plainGradient);
    }
  }
}

TEST_CASE("W is zero exactly at a configuration with the target strain", "[energy]")
{
  for (const Grid& grid : sampleGrids())
  {
    const ReferenceGeometry geometry = buildReferenceGeometry(grid.points, grid.cells);
    Eigen::Matrix2d A;
    A << 0.7, -0.6, 0.4, 1.1;
    const Points Y = affine(grid.points, A, Eigen::Vector2d(3.0, 1.0));
    const StrainField strain = quadratureStrains(geometry, Y);
    const StrainTarget target{ &geometry, &strain, 1.0 };
    const DofMap dofs = makeDofMap(Y.rows(), {});
    Eigen::VectorXd gradient;
    CHECK(evaluateObjective(target, Y, dofs, &gradient) < 1e-28);
    CHECK(gradient.norm() < 1e-13);
  }
}

/// Checks that jacobiEigenDecomposition of A gives A's eigenvalues (against Eigen's solver) and an
/// orthogonal eigenbasis that rebuilds A.
template <typename Matrix>
void checkEigenDecomposition(const Matrix& A)
{
  Matrix diagonalized = A, vectors;
  jacobiEigenDecomposition(diagonalized, vectors);
  const double scale = std::max(A.norm(), 1e-300);
  const Eigen::Index n = A.rows();
  CHECK((vectors.transpose() * vectors - Matrix::Identity(n, n)).norm() < 1e-13);
  CHECK((diagonalized - Matrix(diagonalized.diagonal().asDiagonal())).norm() <= 1e-15 * scale);
  CHECK((vectors * diagonalized.diagonal().asDiagonal() * vectors.transpose() - A).norm() <
    1e-13 * scale);
  Eigen::VectorXd values = diagonalized.diagonal();
  std::sort(values.data(), values.data() + n);
  const Eigen::VectorXd expected = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A).eigenvalues();
  CHECK((values - expected).norm() < 1e-13 * scale);
}

template <int N>
void checkEigenDecompositions(std::mt19937& random)
{
  using Fixed = Eigen::Matrix<double, N, N>;
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 50; ++trial)
  {
    Fixed A = Fixed::NullaryExpr([&] { return unit(random); });
    A = (A + A.transpose()).eval();
    // Every other one with a repeated eigenvalue (a multiple of the identity plus rank one);
    // each scaled by 10^-8 to 10^8.
    if (trial % 2 == 1)
    {
      const Eigen::Matrix<double, N, 1> u = Eigen::Matrix<double, N, 1>::NullaryExpr([&] { return unit(random); });
      A = 3.0 * Fixed::Identity() + u * u.transpose();
    }
    A *= std::pow(10.0, 8.0 * unit(random));
    checkEigenDecomposition(A);
    checkEigenDecomposition(Eigen::MatrixXd(A));
  }
  checkEigenDecomposition(Fixed(Fixed::Zero()));
  checkEigenDecomposition(Fixed(Eigen::Matrix<double, N, 1>::LinSpaced(-1.0, 2.0).asDiagonal()));
}

TEST_CASE("Jacobi rotations in the round-robin order diagonalize symmetric matrices of any size",
  "[energy]")
{
  std::mt19937 random(7);
  checkEigenDecompositions<1>(random);
  checkEigenDecompositions<2>(random);
  checkEigenDecompositions<3>(random);
  checkEigenDecompositions<4>(random);
  checkEigenDecompositions<5>(random);
  checkEigenDecompositions<6>(random);
  checkEigenDecompositions<7>(random);
  checkEigenDecompositions<8>(random);
  checkEigenDecompositions<11>(random);
}

TEST_CASE("the projected tangent of a cell in the barrier's zone is its exact one with negative "
          "eigenvalues reflected", "[energy]")
{
  // The projection works on the relative motions of a cell's vertices (its tangent vanishes on
  // translations); here the whole space of the mesh's dofs is diagonalized instead.
  std::mt19937 random(11);
  for (const Grid& grid : sampleGrids())
  {
    if (grid.points.rows() > 20)
    {
      continue; // a dense diagonalization per cell: the small grids suffice
    }
    Problem problem = randomProblem(grid, 1.0, random);
    const StrainField stretched = problem.strain.array() + 1.0;
    const DofMap dofs = makeDofMap(problem.V.rows(), {});
    for (Eigen::Index c = 0; c < grid.cells.rows(); ++c)
    {
      const Cells cell = grid.cells.row(c);
      const ReferenceGeometry geometry = buildReferenceGeometry(grid.points, cell);
      const int first = problem.geometry.firstPoint[c];
      const StrainField strain =
        stretched.middleRows(first, problem.geometry.firstPoint[c + 1] - first);
      // Every corner in the barrier's zone: the barrier's terms are in the cell's matrix, which
      // is projected as a whole.
      const Eigen::VectorXd minimumCornerArea =
        Eigen::VectorXd::Constant(1, 0.2 * minCornerArea(problem.V, cell, 0));
      const StrainTarget target{ &geometry, &strain, 1.0, &minimumCornerArea, 10.0 };
      TangentPattern pattern = analyseTangentPattern(cell, dofs);
      evaluateObjective(target, problem.V, dofs, nullptr, TangentKind::Exact, &pattern);
      Eigen::MatrixXd diagonalized = denseTangent(pattern);
      const double scale = diagonalized.norm();
      Eigen::MatrixXd vectors;
      jacobiEigenDecomposition(diagonalized, vectors);
      const Eigen::ArrayXd values = diagonalized.diagonal().array();
      REQUIRE(values.minCoeff() < -1e-6 * scale); // there is negative curvature to reflect
      const Eigen::ArrayXd reflected =
        (values < 0.0).select(-negativeCurvatureReflection * values, values);
      const Eigen::MatrixXd expected =
        vectors * reflected.matrix().asDiagonal() * vectors.transpose();
      evaluateObjective(target, problem.V, dofs, nullptr, TangentKind::Projected, &pattern);
      CHECK((denseTangent(pattern) - expected).norm() <= 1e-10 * scale);
    }
  }
}

TEST_CASE("a cell's projected tangent clear of the barrier adds the geometric term of its "
          "stresses' reflected negative part", "[energy]")
{
  // The geometric term of Eq. 10 at a quadrature point of weight w is, for vertices i and j,
  // w g_i^T S g_j I with S the stress [[r_x, s r_xy], [s r_xy, r_y]] of the strain residual r:
  // the projection replaces each negative eigenvalue l of S by negativeCurvatureReflection |l|.
  // Random targets, and targets stretched alike along x and y (S = -w I: no positive
  // eigenvalue).
  std::mt19937 random(13);
  int reflectedPoints = 0;
  for (const Grid& grid : sampleGrids())
  {
    for (const bool isotropic : { false, true })
    {
      Problem problem = randomProblem(grid, 1.0, random);
      if (isotropic)
      {
        problem.strain = quadratureStrains(problem.geometry, problem.V);
        problem.strain.leftCols<2>().array() += 1.0;
      }
      const DofMap dofs = makeDofMap(problem.V.rows(), {});
      TangentPattern pattern = analyseTangentPattern(grid.cells, dofs);
      const double shearWeight = 0.5;
      const StrainTarget target{ &problem.geometry, &problem.strain, shearWeight };
      evaluateObjective(target, problem.V, dofs, nullptr, TangentKind::Exact, &pattern);
      Eigen::MatrixXd expected = denseTangent(pattern);
      for (Eigen::Index c = 0; c < grid.cells.rows(); ++c)
      {
        const int n = cellSize(grid.cells, c);
        for (int p = problem.geometry.firstPoint[c]; p < problem.geometry.firstPoint[c + 1]; ++p)
        {
          const QuadraturePoint& q = problem.geometry.points[p];
          const StrainVector r =
            greenLagrangeStrain(deformationGradient(problem.geometry, problem.V, c, q)) -
            problem.strain.row(p).transpose();
          Eigen::Matrix2d stress;
          stress << r(0), shearWeight * r(2), shearWeight * r(2), r(1);
          const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eigen(stress);
          const Eigen::Array2d values = eigen.eigenvalues().array();
          reflectedPoints += values.minCoeff() < 0.0 ? 1 : 0;
          const Eigen::Array2d added =
            (values < 0.0).select(-(1.0 + negativeCurvatureReflection) * values, 0.0);
          const Eigen::Matrix2d addedStress =
            eigen.eigenvectors() * added.matrix().asDiagonal() * eigen.eigenvectors().transpose();
          for (int i = 0; i < n; ++i)
          {
            for (int j = 0; j < n; ++j)
            {
              const double term = q.weight *
                q.shapeGradients.row(i).dot(addedStress * q.shapeGradients.row(j).transpose());
              for (int axis = 0; axis < 2; ++axis)
              {
                expected(dofs.reduced[2 * grid.cells(c, i) + axis],
                  dofs.reduced[2 * grid.cells(c, j) + axis]) += term;
              }
            }
          }
        }
      }
      evaluateObjective(target, problem.V, dofs, nullptr, TangentKind::Projected, &pattern);
      INFO(grid.points.rows() << " points, " << grid.cells.rows() << " cells, isotropic "
                              << isotropic);
      CHECK((denseTangent(pattern) - expected).norm() <= 1e-12 * expected.norm());
    }
  }
  CHECK(reflectedPoints > 10); // the case at issue occurs
}

TEST_CASE("projected tangent is positive semi-definite and equals the exact one where that is",
  "[energy]")
{
  std::mt19937 random(5);
  for (const Grid& grid : sampleGrids())
  {
    Problem problem = randomProblem(grid, 1.0, random);
    const DofMap dofs = makeDofMap(problem.V.rows(), {});
    TangentPattern pattern = analyseTangentPattern(grid.cells, dofs);
    // Targets far above the current strain make the geometric term indefinite.
    StrainField stretched = problem.strain.array() + 1.0;
    const StrainTarget stretchTarget{ &problem.geometry, &stretched, 1.0 };
    evaluateObjective(
      stretchTarget, problem.V, dofs, nullptr, TangentKind::Projected, &pattern);
    const Eigen::VectorXd projected = symmetricEigenvalues(denseTangent(pattern));
    CHECK(projected.minCoeff() >= -1e-10 * projected.maxCoeff());
    evaluateObjective(stretchTarget, problem.V, dofs, nullptr, TangentKind::Exact, &pattern);
    CHECK(symmetricEigenvalues(denseTangent(pattern)).minCoeff() < 0.0);

    // Normal strains well below the current ones, same shear: S' - S = I, so every element
    // tangent is already positive semi-definite.
    StrainField relaxed = quadratureStrains(problem.geometry, problem.V);
    relaxed.leftCols<2>().array() -= 1.0;
    const StrainTarget relaxTarget{ &problem.geometry, &relaxed, 1.0 };
    evaluateObjective(relaxTarget, problem.V, dofs, nullptr, TangentKind::Exact, &pattern);
    const Eigen::MatrixXd exactRelaxed = denseTangent(pattern);
    evaluateObjective(relaxTarget, problem.V, dofs, nullptr, TangentKind::Projected, &pattern);
    CHECK((denseTangent(pattern) - exactRelaxed).norm() <= 1e-10 * exactRelaxed.norm());
  }
}

TEST_CASE("W, its gradient and tangent on two threads equal those on one", "[energy]")
{
  std::mt19937 random(3);
  HelperThread helper;
  for (const CellKind kind : { CellKind::Triangles, CellKind::Quads })
  {
    const Grid grid = makeGrid(30, 12, 5.0, 2.0, kind);
    Problem problem = randomProblem(grid, 1.0, random);
    const StrainTarget target{ &problem.geometry, &problem.strain, 1.0 };
    const DofMap dofs = makeDofMap(problem.V.rows(), { 0, 1, 3 });
    TangentPattern pattern = analyseTangentPattern(grid.cells, dofs);
    // Dofs of the left two fifths in part 0, of the right two fifths in part 1, the rest shared.
    std::vector<int> unknownPart(static_cast<size_t>(dofs.freeCount));
    for (size_t d = 0; d < dofs.reduced.size(); ++d)
    {
      const double x = grid.points(static_cast<Eigen::Index>(d / 2), 0);
      if (dofs.reduced[d] >= 0)
      {
        unknownPart[dofs.reduced[d]] = x < 2.0 ? 0 : x > 3.0 ? 1 : 2;
      }
    }
    const CellPartition partition = partitionCells(grid.cells, dofs, unknownPart, &helper);
    // Every cell in one group; no free dof in cells of both thread groups.
    REQUIRE(partition.groups[0].size() + partition.groups[1].size() + partition.groups[2].size() ==
      static_cast<size_t>(grid.cells.rows()));
    std::vector<int> groupOfDof(static_cast<size_t>(dofs.freeCount), -1);
    for (int g = 0; g < 2; ++g)
    {
      CHECK_FALSE(partition.groups[g].empty());
      for (const Eigen::Index c : partition.groups[g])
      {
        for (int j = 0; j < cellSize(grid.cells, c); ++j)
        {
          for (int axis = 0; axis < 2; ++axis)
          {
            const int dof = dofs.reduced[2 * grid.cells(c, j) + axis];
            if (dof >= 0)
            {
              CHECK(groupOfDof[dof] != 1 - g);
              groupOfDof[dof] = g;
            }
          }
        }
      }
    }
    for (const TangentKind tangent : { TangentKind::Exact, TangentKind::Projected })
    {
      Eigen::VectorXd gradient, threadedGradient;
      const double energy = evaluateObjective(target, problem.V, dofs, &gradient, tangent, &pattern);
      const Eigen::MatrixXd matrix = denseTangent(pattern);
      const double threadedEnergy = evaluateObjective(
        target, problem.V, dofs, &threadedGradient, tangent, &pattern, &partition);
      CHECK(std::abs(threadedEnergy - energy) <= 1e-13 * energy);
      CHECK((threadedGradient - gradient).norm() <= 1e-13 * gradient.norm());
      CHECK((denseTangent(pattern) - matrix).norm() <= 1e-13 * matrix.norm());
      CHECK(std::abs(evaluateObjective(target, problem.V, dofs, nullptr, TangentKind::None, nullptr,
                       &partition) - energy) <= 1e-13 * energy);
    }
  }
}
