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
/// The coordinate plane a dataset lies in: world axis normalAxis (0, 1, 2 for x, y, z) is
/// constant, at offset, and the core's x and y are world axes xAxis() and yAxis(), which turn
/// counter-clockwise seen from the positive normal (x, y for z = const; z, x for y = const; y, z
/// for x = const).
struct CoordinatePlane
{
  int normalAxis = 2;
  double offset = 0.0;
  int xAxis() const { return (normalAxis + 1) % 3; }
  int yAxis() const { return (normalAxis + 2) % 3; }
  /// "x", "y" or "z", the constant axis.
  const char* normalName() const { return normalAxis == 0 ? "x" : normalAxis == 1 ? "y" : "z"; }
};

/// A planar triangle/quad mesh read from a VTK dataset.
struct VtkPlanarMesh
{
  /// The plane's coordinates of every point, #V by 2.
  Points points;
  /// Triangles and quadrilaterals in VTK's vertex order (pixels reordered as quads), #C by 4.
  Cells cells;
  /// The plane of all points.
  CoordinatePlane plane;
};

/// Reads dataset (named name in messages): points must lie in a plane of constant z, or else
/// of constant y or x; cells must be triangles, quadrilaterals or pixels (polygons of 3 or 4
/// points count as such).
Status readPlanarMesh(vtkPointSet* dataset, const char* name, VtkPlanarMesh& mesh);

/// Reads the boundary loops of a shape from dataset (polydata or an unstructured grid; named
/// name in messages): polygons (last point may repeat the first), and lines or polylines that
/// close or chain into closed loops; polygons (triangles, quads, pixels, triangle strips) that
/// share edges are a mesh, whose boundary is read (findOutlineLoops), its anchored interior
/// points inner anchors. The point array AnchorId, when present, gives the loops' anchors, and
/// vertex cells whose points have an AnchorId >= 0 the inner anchors. Points must lie in a
/// coordinate plane (as for readPlanarMesh), returned in plane. Fails on open loops, non-planar
/// points and cells of other types.
Status readShape(vtkPointSet* dataset, const char* name, Shape& shape, CoordinatePlane& plane);

/// Writes the rows of V, coordinates in plane, into points as world positions, resizing it.
void writePoints(const Points& V, const CoordinatePlane& plane, vtkPoints* points);
} // namespace strainmorph

#endif
