#include "vtkStrainMorphConversion.h"

#include "OutlineLoops.h"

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

/// The coordinate plane of dataset's points (z = const first, as most 2D data comes, then y,
/// then x: within 10^-9 of the points' extent), and their coordinates in it, #P by 2; fails
/// when no axis is constant, the message starting with what. Points with a non-finite
/// coordinate are left to the core's checks (z = const assumed).
Status findCoordinatePlane(
  vtkPointSet* dataset, const std::string& what, CoordinatePlane& plane, Points& coordinates)
{
  const vtkIdType pointCount = dataset->GetNumberOfPoints();
  double low[3] = { 0.0, 0.0, 0.0 };
  double high[3] = { 0.0, 0.0, 0.0 };
  bool finite = true;
  for (vtkIdType p = 0; p < pointCount; ++p)
  {
    const double* x = dataset->GetPoint(p);
    for (int axis = 0; axis < 3; ++axis)
    {
      finite = finite && std::isfinite(x[axis]);
      low[axis] = p == 0 ? x[axis] : std::min(low[axis], x[axis]);
      high[axis] = p == 0 ? x[axis] : std::max(high[axis], x[axis]);
    }
  }
  plane = CoordinatePlane();
  if (finite)
  {
    const double extent = std::sqrt((high[0] - low[0]) * (high[0] - low[0]) +
      (high[1] - low[1]) * (high[1] - low[1]) + (high[2] - low[2]) * (high[2] - low[2]));
    plane.normalAxis = -1;
    for (const int axis : { 2, 1, 0 })
    {
      if (plane.normalAxis < 0 && high[axis] - low[axis] <= 1e-9 * extent)
      {
        plane.normalAxis = axis;
      }
    }
    if (plane.normalAxis < 0)
    {
      return failureOf(what, " is not planar: its points span x [", low[0], ", ", high[0],
        "], y [", low[1], ", ", high[1], "] and z [", low[2], ", ", high[2],
        "]; give it in a plane of constant z (or x or y)");
    }
  }
  plane.offset = low[plane.normalAxis];
  coordinates.resize(pointCount, 2);
  for (vtkIdType p = 0; p < pointCount; ++p)
  {
    const double* x = dataset->GetPoint(p);
    coordinates.row(p) << x[plane.xAxis()], x[plane.yAxis()];
  }
  return Status::success();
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
  const Status planar =
    findCoordinatePlane(dataset, std::string("the ") + name + " mesh", mesh.plane, mesh.points);
  if (!planar.ok)
  {
    return planar;
  }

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

Status readShape(vtkPointSet* dataset, const char* name, Shape& shape, CoordinatePlane& plane)
{
  std::ostringstream message;
  message << "the " << name << " shape ";
  const vtkIdType pointCount = dataset->GetNumberOfPoints();
  if (pointCount == 0)
  {
    message << "is empty";
    return Status::failure(message.str());
  }
  Points positions;
  const Status planar =
    findCoordinatePlane(dataset, std::string("the ") + name + " shape", plane, positions);
  if (!planar.ok)
  {
    return planar;
  }
  vtkDataArray* anchorArray = dataset->GetPointData()->GetArray("AnchorId");
  // Each cell by its kind: polygons (triangle strips as their triangles), polylines, vertices.
  PointIdLists polygons, lines, vertices;
  vtkNew<vtkIdList> cellPoints;
  for (vtkIdType c = 0; c < dataset->GetNumberOfCells(); ++c)
  {
    dataset->GetCellPoints(c, cellPoints);
    const vtkIdType* ids = cellPoints->GetPointer(0);
    std::vector<long long> points(ids, ids + cellPoints->GetNumberOfIds());
    switch (const int type = dataset->GetCellType(c))
    {
      case VTK_TRIANGLE:
      case VTK_QUAD:
      case VTK_POLYGON:
        polygons.push_back(std::move(points));
        break;
      case VTK_PIXEL: // its points in rows, not round
        std::swap(points[2], points[3]);
        polygons.push_back(std::move(points));
        break;
      case VTK_TRIANGLE_STRIP:
        for (size_t k = 0; k + 2 < points.size(); ++k)
        {
          polygons.push_back({ points[k], points[k + 1], points[k + 2] });
        }
        break;
      case VTK_LINE:
      case VTK_POLY_LINE:
        lines.push_back(std::move(points));
        break;
      case VTK_VERTEX:
      case VTK_POLY_VERTEX:
        vertices.push_back(std::move(points));
        break;
      case VTK_EMPTY_CELL:
        break;
      default:
        message << "has a " << cellTypeName(type) << " (cell " << c
                << "): give polygons, lines or a mesh of polygons";
        return Status::failure(message.str());
    }
  }
  OutlineLoops outline;
  const Status found = findOutlineLoops(positions, polygons, lines, outline);
  if (!found.ok)
  {
    message << found.message;
    return Status::failure(message.str());
  }
  if (outline.loops.empty())
  {
    message << "has no boundary loop (give polygons or closed polylines)";
    return Status::failure(message.str());
  }
  // A position's anchor: the largest AnchorId of the points there.
  std::vector<int> anchorAt(static_cast<size_t>(pointCount), -1);
  for (vtkIdType p = 0; anchorArray && p < pointCount; ++p)
  {
    int& anchor = anchorAt[static_cast<size_t>(outline.representative[static_cast<size_t>(p)])];
    anchor = std::max(anchor, static_cast<int>(anchorArray->GetComponent(p, 0)));
  }
  shape = Shape{};
  for (const std::vector<long long>& loop : outline.loops)
  {
    Points points(static_cast<Eigen::Index>(loop.size()), 2);
    std::vector<int> anchors(loop.size(), -1);
    for (size_t k = 0; k < loop.size(); ++k)
    {
      points.row(static_cast<Eigen::Index>(k)) = positions.row(loop[k]);
      anchors[k] = anchorAt[static_cast<size_t>(loop[k])];
    }
    shape.loops.push_back(points);
    shape.anchors.push_back(anchors);
  }
  // Inner anchors: anchored points of vertex cells, and anchored interior points of a mesh.
  std::vector<long long> inner;
  for (const std::vector<long long>& vertex : vertices)
  {
    for (const long long p : vertex)
    {
      inner.push_back(outline.representative[static_cast<size_t>(p)]);
    }
  }
  inner.insert(inner.end(), outline.interiorPoints.begin(), outline.interiorPoints.end());
  std::vector<char> taken(static_cast<size_t>(pointCount), 0);
  for (const long long p : inner)
  {
    if (anchorAt[static_cast<size_t>(p)] < 0 || taken[static_cast<size_t>(p)])
    {
      continue;
    }
    taken[static_cast<size_t>(p)] = 1;
    shape.innerAnchors.conservativeResize(shape.innerAnchors.rows() + 1, 2);
    shape.innerAnchors.bottomRows<1>() = positions.row(p);
    shape.innerAnchorIds.push_back(anchorAt[static_cast<size_t>(p)]);
  }
  return Status::success();
}

void writePoints(const Points& V, const CoordinatePlane& plane, vtkPoints* points)
{
  points->SetDataTypeToDouble();
  points->SetNumberOfPoints(V.rows());
  double x[3];
  x[plane.normalAxis] = plane.offset;
  for (Eigen::Index p = 0; p < V.rows(); ++p)
  {
    x[plane.xAxis()] = V(p, 0);
    x[plane.yAxis()] = V(p, 1);
    points->SetPoint(p, x);
  }
}
} // namespace strainmorph
