/**
 * @file Mesh.h
 * @brief Plain Eigen types for planar meshes of triangles and quadrilaterals.
 */
#ifndef strainmorph_Mesh_h
#define strainmorph_Mesh_h

#include <Eigen/Core>

namespace strainmorph
{
/// Vertex positions, #V by 2, one (x, y) row per vertex. Row-major so that the
/// positions flatten to the degree-of-freedom vector (x0, y0, x1, y1, ...).
using Points = Eigen::Matrix<double, Eigen::Dynamic, 2, Eigen::RowMajor>;

/// Cells, #C by 4 vertex ids in counter-clockwise order; a triangle has -1 in column 3.
using Cells = Eigen::Matrix<int, Eigen::Dynamic, 4, Eigen::RowMajor>;

/// Number of vertices of cell c (3 or 4).
inline int cellSize(const Cells& cells, Eigen::Index c)
{
  return cells(c, 3) < 0 ? 3 : 4;
}

/// Signed area of cell c at positions V (shoelace formula; > 0 when counter-clockwise).
double signedCellArea(const Points& V, const Cells& cells, Eigen::Index c);

/// Smallest signed corner area of cell c: min over corners of the cross product of the two
/// edges leaving that corner. Positive exactly when the cell is a counter-clockwise triangle or
/// a strictly convex counter-clockwise quadrilateral, i.e. when its FE map is invertible.
double minCornerArea(const Points& V, const Cells& cells, Eigen::Index c);

/// Number of cells whose minCornerArea at V is not above its bound: minimumCornerArea(c) when
/// given (size #C), else 0.
Eigen::Index countInvalidCells(
  const Points& V, const Cells& cells, const Eigen::VectorXd* minimumCornerArea = nullptr);

/// Length of the diagonal of the axis-aligned bounding box of V.
double boundingBoxDiagonal(const Points& V);
} // namespace strainmorph

#endif
