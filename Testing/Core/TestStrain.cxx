// Strain (Eq. 1) and its interpolation in time (Eqs. 2, 3 and PrincipalStretch).
#include "Interpolation.h"
#include "ReferenceGeometry.h"
#include "Strain.h"
#include "SymmetricEigen.h"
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
Eigen::Matrix2d rotation(double angle)
{
  return Eigen::Rotation2Dd(angle).toRotationMatrix();
}
} // namespace

TEST_CASE("Green-Lagrange strain of analytic deformations", "[strain]")
{
  CHECK(greenLagrangeStrain(Eigen::Matrix2d::Identity()).norm() == 0.0);
  for (const double angle : { 0.3, -2.0, 3.1 })
  {
    CHECK(greenLagrangeStrain(rotation(angle)).norm() < 1e-15);
  }
  const Eigen::Matrix2d stretch = Eigen::Vector2d(1.5, 0.7).asDiagonal();
  CHECK((greenLagrangeStrain(stretch) - StrainVector(0.625, -0.255, 0.0)).norm() < 1e-15);
  Eigen::Matrix2d shear;
  shear << 1.0, 0.4, 0.0, 1.0;
  CHECK((greenLagrangeStrain(shear) - StrainVector(0.0, 0.08, 0.4)).norm() < 1e-15);
  // Rotating after deforming changes nothing.
  CHECK((greenLagrangeStrain(rotation(1.1) * shear) - greenLagrangeStrain(shear)).norm() < 1e-15);
}

TEST_CASE("cell strain of an affine map is its strain, on every mesh", "[strain]")
{
  Eigen::Matrix2d A;
  A << 1.3, 0.4, -0.2, 0.8;
  const StrainVector expected = greenLagrangeStrain(A);
  for (const Grid& grid : sampleGrids())
  {
    for (const double scale : { 1e-3, 1.0, 1e4 })
    {
      const Points X = scale * grid.points;
      const ReferenceGeometry geometry = buildReferenceGeometry(X, grid.cells);
      const Points Y = affine(X, A, Eigen::Vector2d(scale, -2.0 * scale));
      const StrainField quadrature = quadratureStrains(geometry, Y);
      const StrainField cells = cellStrains(geometry, Y);
      CHECK((quadrature.rowwise() - expected.transpose()).cwiseAbs().maxCoeff() < 1e-12);
      CHECK((cells.rowwise() - expected.transpose()).cwiseAbs().maxCoeff() < 1e-12);
      double area = 0.0;
      for (const QuadraturePoint& q : geometry.points)
      {
        area += q.weight;
      }
      double polygonArea = 0.0;
      for (Eigen::Index c = 0; c < grid.cells.rows(); ++c)
      {
        polygonArea += signedCellArea(X, grid.cells, c);
      }
      CHECK(area == Approx(polygonArea).epsilon(1e-12));
    }
  }
}

TEST_CASE("every interpolation starts at zero strain and ends at the target", "[interpolation]")
{
  const std::vector<StrainVector> targets = { { 0.3, -0.2, 0.5 }, { 2.0, 0.1, -1.5 },
    { -0.4, -0.45, 0.05 }, { 0.0, 0.0, 0.0 } };
  for (const Interpolation mode :
    { Interpolation::Linear, Interpolation::Modified, Interpolation::PrincipalStretch })
  {
    for (const StrainVector& target : targets)
    {
      CHECK(interpolateStrain(mode, target, 0.0).norm() < 1e-15);
      CHECK((interpolateStrain(mode, target, 1.0) - target).norm() < 1e-13);
    }
  }
  CHECK((interpolateStrain(Interpolation::Linear, targets[0], 0.25) - 0.25 * targets[0]).norm() <
    1e-15);
}

TEST_CASE("a strain path made once interpolates every row as interpolateStrain does", "[interpolation]")
{
  std::mt19937 random(7);
  std::uniform_real_distribution<double> normal(-0.45, 2.0), shear(-3.0, 3.0);
  StrainField targets(200, 3);
  for (Eigen::Index i = 0; i < targets.rows(); ++i)
  {
    targets.row(i) << normal(random), normal(random), shear(random);
  }
  for (const Interpolation mode :
    { Interpolation::Linear, Interpolation::Modified, Interpolation::PrincipalStretch })
  {
    const StrainPath path = strainPath(mode, targets);
    for (const double t : { 0.0, 1e-6, 0.3, 0.5, 0.97, 1.0 })
    {
      const StrainField along = interpolateStrains(path, t);
      REQUIRE(along.rows() == targets.rows());
      for (Eigen::Index i = 0; i < targets.rows(); ++i)
      {
        // The same arithmetic in the same order: equal to the last bit.
        CHECK(along.row(i).transpose() == interpolateStrain(mode, targets.row(i).transpose(), t));
      }
    }
  }
}

TEST_CASE("Modified interpolation makes stretches and the shear angle linear", "[interpolation]")
{
  const StrainVector target(0.8, -0.3, 0.7);
  for (const double t : { 0.1, 0.5, 0.9 })
  {
    const StrainVector e = interpolateStrain(Interpolation::Modified, target, t);
    for (int axis = 0; axis < 2; ++axis)
    {
      const double expected = 1.0 + t * (std::sqrt(1.0 + 2.0 * target(axis)) - 1.0);
      CHECK(std::sqrt(1.0 + 2.0 * e(axis)) == Approx(expected).epsilon(1e-14));
    }
    CHECK(std::atan(e(2)) == Approx(t * std::atan(target(2))).epsilon(1e-14));
  }
}

TEST_CASE("PrincipalStretch blends principal stretches linearly and is frame-invariant",
  "[interpolation]")
{
  Eigen::Matrix2d F;
  F << 1.6, 0.5, -0.3, 0.9;
  const StrainVector target = greenLagrangeStrain(F);
  Eigen::Vector2d singularValues = symmetricEigenvalues(Eigen::Matrix2d(F.transpose() * F)).cwiseSqrt();
  std::sort(singularValues.data(), singularValues.data() + 2);
  for (const double t : { 0.2, 0.5, 0.75 })
  {
    const StrainVector e = interpolateStrain(Interpolation::PrincipalStretch, target, t);
    Eigen::Vector2d stretches = symmetricEigenvalues(rightCauchyGreen(e)).cwiseSqrt();
    std::sort(stretches.data(), stretches.data() + 2);
    const Eigen::Vector2d expected =
      Eigen::Vector2d::Ones() + t * (singularValues - Eigen::Vector2d::Ones());
    CHECK((stretches - expected).norm() < 1e-13);

    // Rotating the reference axes by Q rotates the interpolated tensor the same way.
    const Eigen::Matrix2d Q = rotation(0.7);
    const StrainVector rotatedTarget = greenLagrangeStrain(F * Q);
    const StrainVector rotated =
      interpolateStrain(Interpolation::PrincipalStretch, rotatedTarget, t);
    const Eigen::Matrix2d C = Q.transpose() * rightCauchyGreen(e) * Q;
    CHECK((rightCauchyGreen(rotated) - C).norm() < 1e-13);
  }
}

TEST_CASE("PrincipalStretch shrinks a cell collapsed beyond rounding uniformly, not to NaN",
  "[interpolation]")
{
  // A stretch of 10^-9 (or less) leaves E = -1/2 to the last digit: C = I + 2 E is zero.
  for (const double stretch : { 1e-9, 1e-12, 0.0 })
  {
    const StrainVector target = greenLagrangeStrain(stretch * Eigen::Matrix2d::Identity());
    for (const double t : { 0.25, 0.5, 0.9 })
    {
      INFO("stretch " << stretch << ", t " << t);
      const StrainVector e = interpolateStrain(Interpolation::PrincipalStretch, target, t);
      const double uniform = 0.5 * ((1.0 - t) * (1.0 - t) - 1.0);
      CHECK((e - StrainVector(uniform, uniform, 0.0)).norm() < 1e-12);
    }
  }
}

TEST_CASE("PrincipalStretch equals Modified for a stretch along the axes", "[interpolation]")
{
  const StrainVector target = greenLagrangeStrain(Eigen::Vector2d(2.0, 0.6).asDiagonal());
  for (const double t : { 0.3, 0.6 })
  {
    CHECK((interpolateStrain(Interpolation::PrincipalStretch, target, t) -
            interpolateStrain(Interpolation::Modified, target, t))
            .norm() < 1e-14);
  }
}
