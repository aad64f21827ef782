/**
 * @file vtkStrainMorphConversion.h
 * @brief Private helpers that turn VTK datasets into the core's Eigen types and back.
 *
 * Not wrapped: keeps Eigen out of the public filter headers.
 */
#ifndef vtkStrainMorphConversion_h
#define vtkStrainMorphConversion_h

#include "Core/Mesh.h"
#include "Core/Status.h"

#include "vtkType.h"

class vtkPointSet;
class vtkPoints;

namespace strainmorph
{
/// A planar triangle/quad mesh read from a VTK dataset.
struct VtkPlanarMesh
{
  /// (x, y) of every point, #V by 2.
  Points points;
  /// Triangles and quadrilaterals in VTK's vertex order (pixels reordered as quads), #C by 4.
  Cells cells;
  /// The common z of all points.
  double z = 0.0;
};

/// Reads dataset (named name in messages): points must share one z; cells must be triangles,
/// quadrilaterals or pixels (polygons of 3 or 4 points count as such).
Status readPlanarMesh(vtkPointSet* dataset, const char* name, VtkPlanarMesh& mesh);

/// Writes (x, y) rows of V at height z into points, resizing it.
void writePoints(const Points& V, double z, vtkPoints* points);
} // namespace strainmorph

#endif
