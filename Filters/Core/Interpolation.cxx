#include "Interpolation.h"

#include <Eigen/LU>

#include <algorithm>
#include <cmath>

namespace strainmorph
{
namespace
{
/// Strain of a line element whose stretch blends linearly from 1 to the one of strain e.
double blendedNormalStrain(double e, double t)
{
  const double stretch = t * std::sqrt(std::max(0.0, 1.0 + 2.0 * e)) + (1.0 - t);
  return 0.5 * (stretch * stretch - 1.0);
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
} // namespace

StrainVector interpolateStrain(Interpolation mode, const StrainVector& target, double t)
{
  switch (mode)
  {
    case Interpolation::Linear:
      return t * target;
    case Interpolation::Modified:
      return StrainVector(blendedNormalStrain(target(0), t), blendedNormalStrain(target(1), t),
        std::tan(t * std::atan(target(2))));
    case Interpolation::PrincipalStretch:
    {
      const Eigen::Matrix2d U = (1.0 - t) * Eigen::Matrix2d::Identity() +
        t * sqrtSymmetric2(rightCauchyGreen(target));
      const Eigen::Matrix2d E = 0.5 * (U * U - Eigen::Matrix2d::Identity());
      return StrainVector(E(0, 0), E(1, 1), 2.0 * E(0, 1));
    }
  }
  return target;
}

StrainField interpolateStrains(Interpolation mode, const StrainField& target, double t)
{
  StrainField result(target.rows(), 3);
  for (Eigen::Index i = 0; i < target.rows(); ++i)
  {
    result.row(i) = interpolateStrain(mode, target.row(i).transpose(), t).transpose();
  }
  return result;
}

double shearWeight(Interpolation mode)
{
  return mode == Interpolation::PrincipalStretch ? 0.5 : 1.0;
}
} // namespace strainmorph
