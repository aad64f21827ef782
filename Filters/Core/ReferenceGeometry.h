/**
 * @file ReferenceGeometry.h
 * @brief Quadrature points and shape-function gradients of a mesh in its reference shape.
 *
 * Linear triangles use one point (exact: their strain is constant); bilinear quadrilaterals use
 * 2 x 2 Gauss points. Strains of any configuration are measured against this reference.
 */
#ifndef strainmorph_ReferenceGeometry_h
#define strainmorph_ReferenceGeometry_h

#include "Mesh.h"

#include <vector>

namespace strainmorph
{
/// One quadrature point of a cell.
struct QuadraturePoint
{
  /// Integration weight: the reference area this point stands for.
  double weight = 0.0;
  /// Gradients dN_j/dX of the cell's shape functions, row j for cell vertex j (row 3 is zero for
  /// triangles).
  Eigen::Matrix<double, 4, 2> shapeGradients = Eigen::Matrix<double, 4, 2>::Zero();
};

/// Quadrature of every cell of a mesh in its reference configuration.
struct ReferenceGeometry
{
  /// The cells, as given.
  Cells cells;
  /// Offsets into points: cell c owns points[firstPoint[c] .. firstPoint[c + 1]). Size #C + 1.
  std::vector<int> firstPoint;
  /// All quadrature points, cell by cell. Size #Q.
  std::vector<QuadraturePoint> points;
};

/// Builds the quadrature of cells at reference positions X (#V by 2). Cells must be valid
/// (positive corner areas) at X.
ReferenceGeometry buildReferenceGeometry(const Points& X, const Cells& cells);

/// Deformation gradient F = dx/dX (2 x 2) at quadrature point q of cell c, which has N
/// vertices, for positions V. Inline: the morph's assembly evaluates it for every cell.
template <int N>
inline Eigen::Matrix2d deformationGradient(
  const ReferenceGeometry& geometry, const Points& V, Eigen::Index c, const QuadraturePoint& q)
{
  Eigen::Matrix2d F = V.row(geometry.cells(c, 0)).transpose() * q.shapeGradients.row(0);
  for (int j = 1; j < N; ++j)
  {
    F.noalias() += V.row(geometry.cells(c, j)).transpose() * q.shapeGradients.row(j);
  }
  return F;
}

/// The same for a cell of either size.
inline Eigen::Matrix2d deformationGradient(
  const ReferenceGeometry& geometry, const Points& V, Eigen::Index c, const QuadraturePoint& q)
{
  return cellSize(geometry.cells, c) == 3 ? deformationGradient<3>(geometry, V, c, q)
                                          : deformationGradient<4>(geometry, V, c, q);
}
} // namespace strainmorph

#endif
