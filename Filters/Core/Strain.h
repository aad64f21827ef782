/**
 * @file Strain.h
 * @brief Green-Lagrange strain (Eq. 1 of Yan, Hu & Martin) in the engineering vector form.
 */
#ifndef strainmorph_Strain_h
#define strainmorph_Strain_h

#include "ReferenceGeometry.h"

namespace strainmorph
{
/// Strain (epsilon_x, epsilon_y, gamma_xy): gamma_xy is the engineering shear, twice the
/// off-diagonal of the Green-Lagrange tensor E = (F^T F - I) / 2.
using StrainVector = Eigen::Vector3d;

/// Strain per row, #rows by 3.
using StrainField = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;

/// Green-Lagrange strain of deformation gradient F (Eq. 1).
inline StrainVector greenLagrangeStrain(const Eigen::Matrix2d& F)
{
  return StrainVector(0.5 * (F.col(0).squaredNorm() - 1.0), 0.5 * (F.col(1).squaredNorm() - 1.0),
    F.col(0).dot(F.col(1)));
}

/// Right Cauchy-Green tensor C = I + 2E of a strain vector.
inline Eigen::Matrix2d rightCauchyGreen(const StrainVector& e)
{
  Eigen::Matrix2d C;
  C << 1.0 + 2.0 * e(0), e(2), e(2), 1.0 + 2.0 * e(1);
  return C;
}

/// Strain at every quadrature point of geometry for positions V (#V by 2): #Q by 3.
StrainField quadratureStrains(const ReferenceGeometry& geometry, const Points& V);

/// Quadrature-weighted mean strain of every cell for positions V: #C by 3.
StrainField cellStrains(const ReferenceGeometry& geometry, const Points& V);
} // namespace strainmorph

#endif
