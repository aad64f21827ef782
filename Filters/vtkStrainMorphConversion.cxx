#include "vtkStrainMorphConversion.h"

#include "vtkCellType.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"

#include <cmath>
#include <sstream>

namespace strainmorph
{
namespace
{
const char* cellTypeName(int type)
{
  switch (type)
  {
    case VTK_VERTEX:
    case VTK_POLY_VERTEX:
      return "vertex";
    case VTK_LINE:
    case VTK_POLY_LINE:
      return "line";
    case VTK_TRIANGLE_STRIP:
      return "triangle strip";
    case VTK_POLYGON:
      return "polygon";
    case VTK_TETRA:
    case VTK_HEXAHEDRON:
    case VTK_WEDGE:
    case VTK_PYRAMID:
      return "3D cell";
    default:
      return "non-linear or other cell";
  }
}
} // namespace

Status readPlanarMesh(vtkPointSet* dataset, const char* name, VtkPlanarMesh& mesh)
{
  std::ostringstream message;
  const vtkIdType pointCount = dataset->GetNumberOfPoints();
  const vtkIdType cellCount = dataset->GetNumberOfCells();
  if (pointCount == 0 || cellCount == 0)
  {
    message << "the " << name << " mesh is empty (" << pointCount << " points, " << cellCount
            << " cells)";
    return Status::failure(message.str());
  }
  mesh.points.resize(pointCount, 2);
  double zMin = 0.0;
  double zMax = 0.0;
  for (vtkIdType p = 0; p < pointCount; ++p)
  {
    double x[3];
    dataset->GetPoint(p, x);
    mesh.points.row(p) << x[0], x[1];
    zMin = p == 0 ? x[2] : std::min(zMin, x[2]);
    zMax = p == 0 ? x[2] : std::max(zMax, x[2]);
  }
  const double extent = boundingBoxDiagonal(mesh.points);
  if (std::isfinite(extent) && std::isfinite(zMax - zMin) && zMax - zMin > 1e-9 * extent)
  {
    message << "the " << name << " mesh is not planar: z ranges over [" << zMin << ", " << zMax
            << "]; the morph works in a plane z = constant";
    return Status::failure(message.str());
  }
  mesh.z = zMin;

  mesh.cells.resize(cellCount, 4);
  vtkNew<vtkIdList> ids;
  for (vtkIdType c = 0; c < cellCount; ++c)
  {
    const int type = dataset->GetCellType(c);
    dataset->GetCellPoints(c, ids);
    const vtkIdType n = ids->GetNumberOfIds();
    const bool triangle = type == VTK_TRIANGLE || (type == VTK_POLYGON && n == 3);
    const bool quad = type == VTK_QUAD || type == VTK_PIXEL || (type == VTK_POLYGON && n == 4);
    if (!triangle && !quad)
    {
      message << "the " << name << " mesh has an unsupported cell type: cell " << c << " is a "
              << cellTypeName(type) << " (VTK type " << type << ", " << n
              << " points); only triangles and quadrilaterals can be morphed";
      return Status::failure(message.str());
    }
    for (int k = 0; k < 4; ++k)
    {
      // A pixel's points run 0, 1, 3, 2 around its boundary.
      const int source = type == VTK_PIXEL ? (k < 2 ? k : 5 - k) : k;
      mesh.cells(c, k) = k < n ? static_cast<int>(ids->GetId(source)) : -1;
    }
  }
  return Status::success();
}

void writePoints(const Points& V, double z, vtkPoints* points)
{
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(V.rows());
  for (Eigen::Index p = 0; p < V.rows(); ++p)
  {
    points->SetPoint(p, V(p, 0), V(p, 1), z);
  }
}
} // namespace strainmorph
