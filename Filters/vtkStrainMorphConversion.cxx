#include "vtkStrainMorphConversion.h"

#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellType.h"
#include "vtkDataArray.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"
#include "vtkIdList.h"
#include "vtkNew.h"
#include "vtkPointSet.h"
#include "vtkPoints.h"

#include <cmath>
#include <list>
#include <sstream>
#include <vector>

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

Status readShape(vtkPolyData* polydata, const char* name, Shape& shape, double& z)
{
  std::ostringstream message;
  message << "the " << name << " shape ";
  const vtkIdType pointCount = polydata->GetNumberOfPoints();
  if (pointCount == 0)
  {
    message << "is empty";
    return Status::failure(message.str());
  }
  double zMin = 0.0, zMax = 0.0;
  double bounds[6];
  polydata->GetBounds(bounds);
  for (vtkIdType p = 0; p < pointCount; ++p)
  {
    const double zp = polydata->GetPoint(p)[2];
    zMin = p == 0 ? zp : std::min(zMin, zp);
    zMax = p == 0 ? zp : std::max(zMax, zp);
  }
  const double extent = std::hypot(bounds[1] - bounds[0], bounds[3] - bounds[2]);
  if (std::isfinite(zMax - zMin) && zMax - zMin > 1e-9 * extent)
  {
    message << "is not planar: z ranges over [" << zMin << ", " << zMax << "]";
    return Status::failure(message.str());
  }
  z = zMin;
  vtkDataArray* anchorArray = polydata->GetPointData()->GetArray("AnchorId");
  auto anchorOf = [anchorArray](vtkIdType p) {
    return anchorArray ? static_cast<int>(anchorArray->GetComponent(p, 0)) : -1;
  };
  auto samePosition = [polydata](vtkIdType a, vtkIdType b) {
    double pa[3], pb[3];
    polydata->GetPoint(a, pa);
    polydata->GetPoint(b, pb);
    return a == b || (pa[0] == pb[0] && pa[1] == pb[1]);
  };

  std::vector<std::vector<vtkIdType>> loops;
  auto addLoop = [&](std::vector<vtkIdType> ids) {
    ids.erase(std::unique(ids.begin(), ids.end()), ids.end());
    while (ids.size() > 1 && samePosition(ids.front(), ids.back()))
    {
      ids.pop_back();
    }
    loops.push_back(ids);
  };
  vtkIdType n;
  const vtkIdType* ids;
  for (auto it = vtk::TakeSmartPointer(polydata->GetPolys()->NewIterator()); !it->IsDoneWithTraversal();
       it->GoToNextCell())
  {
    it->GetCurrentCell(n, ids);
    addLoop(std::vector<vtkIdType>(ids, ids + n));
  }
  std::list<std::vector<vtkIdType>> open;
  for (auto it = vtk::TakeSmartPointer(polydata->GetLines()->NewIterator()); !it->IsDoneWithTraversal();
       it->GoToNextCell())
  {
    it->GetCurrentCell(n, ids);
    std::vector<vtkIdType> line(ids, ids + n);
    if (line.size() > 2 && samePosition(line.front(), line.back()))
    {
      addLoop(line);
    }
    else if (!line.empty())
    {
      open.push_back(line);
    }
  }
  // Chain open polylines that share end points until they close.
  while (!open.empty())
  {
    std::vector<vtkIdType> chain = open.front();
    open.pop_front();
    bool grown = true;
    while (grown && !(chain.size() > 2 && samePosition(chain.front(), chain.back())))
    {
      grown = false;
      for (auto it = open.begin(); it != open.end(); ++it)
      {
        if (samePosition(it->front(), chain.back()))
        {
          chain.insert(chain.end(), it->begin() + 1, it->end());
        }
        else if (samePosition(it->back(), chain.back()))
        {
          chain.insert(chain.end(), it->rbegin() + 1, it->rend());
        }
        else
        {
          continue;
        }
        open.erase(it);
        grown = true;
        break;
      }
    }
    if (!(chain.size() > 2 && samePosition(chain.front(), chain.back())))
    {
      message << "has an open loop: the polyline from point " << chain.front() << " to point "
              << chain.back() << " does not close";
      return Status::failure(message.str());
    }
    addLoop(chain);
  }
  if (loops.empty())
  {
    message << "has no boundary loop (give polygons or closed polylines)";
    return Status::failure(message.str());
  }
  shape = Shape{};
  for (const std::vector<vtkIdType>& loop : loops)
  {
    Points points(static_cast<Eigen::Index>(loop.size()), 2);
    std::vector<int> anchors(loop.size(), -1);
    for (size_t k = 0; k < loop.size(); ++k)
    {
      const double* x = polydata->GetPoint(loop[k]);
      points.row(static_cast<Eigen::Index>(k)) << x[0], x[1];
      anchors[k] = anchorOf(loop[k]);
    }
    shape.loops.push_back(points);
    shape.anchors.push_back(anchors);
  }
  for (auto it = vtk::TakeSmartPointer(polydata->GetVerts()->NewIterator()); !it->IsDoneWithTraversal();
       it->GoToNextCell())
  {
    it->GetCurrentCell(n, ids);
    for (vtkIdType k = 0; k < n; ++k)
    {
      if (anchorOf(ids[k]) < 0)
      {
        continue;
      }
      const double* x = polydata->GetPoint(ids[k]);
      shape.innerAnchors.conservativeResize(shape.innerAnchors.rows() + 1, 2);
      shape.innerAnchors.bottomRows<1>() << x[0], x[1];
      shape.innerAnchorIds.push_back(anchorOf(ids[k]));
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
