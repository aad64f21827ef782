/**
 * @file vtkStrainMorphConversion.h
 * @brief Private helpers that turn VTK datasets into the core's Eigen types and back.
 *
 * Not wrapped: keeps Eigen out of the public filter headers.
 */
#ifndef vtkStrainMorphConversion_h
#define vtkStrainMorphConversion_h

#include "Core/Mesh.h"
#include "Core/Shape.h"
#include "Core/Status.h"

#include "vtkType.h"

class vtkPointSet;
class vtkPoints;
class vtkPolyData;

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

/// Reads the boundary loops of a shape from dataset (polydata or an unstructured grid; named
/// name in messages): polygons (last point may repeat the first), and lines or polylines that
/// close or chain into closed loops; polygons (triangles, quads, pixels, triangle strips) that
/// share edges are a mesh, whose boundary is read (findOutlineLoops), its anchored interior
/// points inner anchors. The point array AnchorId, when present, gives the loops' anchors, and
/// vertex cells whose points have an AnchorId >= 0 the inner anchors. Points must share one z,
/// returned in z. Fails on open loops, non-planar points and cells of other types.
Status readShape(vtkPointSet* dataset, const char* name, Shape& shape, double& z);

/// Writes (x, y) rows of V at height z into points, resizing it.
void writePoints(const Points& V, double z, vtkPoints* points);
} // namespace strainmorph

#endif
