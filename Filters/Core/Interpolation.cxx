#include "Interpolation.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace strainmorph
{
namespace
{
/// Stretch of a line element whose strain is e.
double lineStretch(double e)
{
  return std::sqrt(std::max(0.0, 1.0 + 2.0 * e));
}

/// Strain of a line element whose stretch blends linearly from 1 to stretch.
double blendedNormalStrain(double stretch, double t)
{
  const double blended = t * stretch + (1.0 - t);
  return 0.5 * (blended * blended - 1.0);
}

/// Symmetric square root of a symmetric positive semi-definite 2 x 2 matrix (closed form).
/// C = 1 + 2 E rounds to zero (or below) where a shape shrank by 10^-8 or more, its strain
/// -1/2 to the last digit: its square root is then zero, not 0 / 0.
Eigen::Matrix2d sqrtSymmetric2(const Eigen::Matrix2d& C)
{
  const double s = std::sqrt(std::max(0.0, C.determinant()));
  const double scale = C.trace() + 2.0 * s;
  return scale > 0.0 ? Eigen::Matrix2d((C + s * Eigen::Matrix2d::Identity()) / std::sqrt(scale))
                     : Eigen::Matrix2d::Zero();
}

/// The time-independent part of the interpolation towards target (see StrainPath): Modified's
/// line stretches and shear angle, PrincipalStretch's right stretch (U00, U11, U01).
Eigen::Vector3d pathInvariant(Interpolation mode, const StrainVector& target)
{
  switch (mode)
  {
    case Interpolation::Linear:
      break;
    case Interpolation::Modified:
      return Eigen::Vector3d(lineStretch(target(0)), lineStretch(target(1)), std::atan(target(2)));
    case Interpolation::PrincipalStretch:
    {
      const Eigen::Matrix2d U = sqrtSymmetric2(rightCauchyGreen(target));
      return Eigen::Vector3d(U(0, 0), U(1, 1), U(0, 1));
    }
  }
  return Eigen::Vector3d::Zero();
}

/// The interpolated strain at time t from target and its pathInvariant.
StrainVector strainAlongPath(
  Interpolation mode, const StrainVector& target, const Eigen::Vector3d& invariant, double t)
{
  switch (mode)
  {
    case Interpolation::Linear:
      return t * target;
    case Interpolation::Modified:
      return StrainVector(blendedNormalStrain(invariant(0), t), blendedNormalStrain(invariant(1), t),
        std::tan(t * invariant(2)));
    case Interpolation::PrincipalStretch:
    {
      Eigen::Matrix2d stretch;
      stretch << invariant(0), invariant(2), invariant(2), invariant(1);
      const Eigen::Matrix2d U = (1.0 - t) * Eigen::Matrix2d::Identity() + t * stretch;
      const Eigen::Matrix2d E = 0.5 * (U * U - Eigen::Matrix2d::Identity());
      return StrainVector(E(0, 0), E(1, 1), 2.0 * E(0, 1));
    }
  }
  return target;
}
} // namespace

StrainVector interpolateStrain(Interpolation mode, const StrainVector& target, double t)
{
  return strainAlongPath(mode, target, pathInvariant(mode, target), t);
}

StrainPath strainPath(Interpolation mode, const StrainField& target)
{
  StrainPath path{ mode, target, StrainField(mode == Interpolation::Linear ? 0 : target.rows(), 3) };
  for (Eigen::Index i = 0; i < path.invariant.rows(); ++i)
  {
    path.invariant.row(i) = pathInvariant(mode, target.row(i).transpose()).transpose();
  }
  return path;
}

StrainField interpolateStrains(const StrainPath& path, double t)
{
  if (path.mode == Interpolation::Linear)
  {
    return t * path.target;
  }
  StrainField result(path.target.rows(), 3);
  for (Eigen::Index i = 0; i < path.target.rows(); ++i)
  {
    result.row(i) =
      strainAlongPath(path.mode, path.target.row(i).transpose(), path.invariant.row(i).transpose(), t)
        .transpose();
  }
  return result;
}

StrainField interpolateStrains(Interpolation mode, const StrainField& target, double t)
{
  return interpolateStrains(strainPath(mode, target), t);
}

double shearWeight(Interpolation mode)
{
  return mode == Interpolation::PrincipalStretch ? 0.5 : 1.0;
}
} // namespace strainmorph
