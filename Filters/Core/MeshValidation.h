/**
 * @file MeshValidation.h
 * @brief Checks that a source/target pair of meshes can be morphed, with messages that name the
 * offending cell or point.
 */
#ifndef strainmorph_MeshValidation_h
#define strainmorph_MeshValidation_h

#include "Mesh.h"
#include "Status.h"

namespace strainmorph
{
/// Checks source and target (#V by 2 each) over cells: vertex ids in range and distinct per
/// cell, finite coordinates, every vertex used, one edge-connected piece, every cell
/// non-degenerate and (quads) strictly convex in both shapes, one orientation for all cells of
/// the source, and the same orientation in the target. On success, orientedCells receives cells,
/// reversed if the meshes are clockwise, so that every cell is counter-clockwise.
Status validateMeshPair(
  const Points& source, const Points& target, const Cells& cells, Cells& orientedCells);
} // namespace strainmorph

#endif
