"""vtkIsomorphicMeshFilter on shapes as VTK's and ParaView's own sources and filters give them: a
regular polygon (the same loop as a polygon and a polyline), the contour of an image (two-point
lines in no order, zero-length ones where it passes through a grid point), meshes of a shape
(quads, triangles, triangle strips, pixels of an unstructured grid), whose boundary is the outline and whose anchored interior
points are inner anchors."""
import math

import numpy as np
import pytest
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkIntArray, vtkPoints
from vtkmodules.vtkCommonDataModel import (
    VTK_PIXEL,
    VTK_QUADRATIC_TRIANGLE,
    vtkCellArray,
    vtkImageData,
    vtkPolyData,
    vtkUnstructuredGrid,
)
from vtkmodules.vtkFiltersCore import vtkContourFilter, vtkStripper, vtkTriangleFilter
from vtkmodules.vtkFiltersSources import vtkDiskSource, vtkPlaneSource, vtkRegularPolygonSource

from strainmorph import MorphError, isomorphic_meshes, morph, time_steps


def triangle_areas(mesh):
    xy = vtk_to_numpy(mesh.GetPoints().GetData())[:, :2].astype(float)
    cells = mesh.GetPolys() if isinstance(mesh, vtkPolyData) else mesh.GetCells()
    t = vtk_to_numpy(cells.GetConnectivityArray()).reshape(-1, 3)
    a, b, c = xy[t[:, 0]], xy[t[:, 1]], xy[t[:, 2]]
    return 0.5 * ((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])


def positions(data):
    return {tuple(p) for p in vtk_to_numpy(data.GetPoints().GetData())[:, :2]}


def field(mesh, name):
    return mesh.GetFieldData().GetArray(name).GetValue(0)


def square(side=2.0):
    points, polys = vtkPoints(), vtkCellArray()
    polys.InsertNextCell(4, [points.InsertNextPoint(x, y, 0.0) for x, y in
                             [(0, 0), (side, 0), (side, side), (0, side)]])
    shape = vtkPolyData()
    shape.SetPoints(points)
    shape.SetPolys(polys)
    return shape


def check_pair(source, target, source_area, boundary):
    """Valid isomorphic meshes of source (area source_area), every position of boundary a vertex
    of its mesh and counted as its boundary points; the morph between them folds no cell."""
    source_mesh, target_mesh = isomorphic_meshes(source, target)
    assert source_mesh.GetNumberOfPoints() == target_mesh.GetNumberOfPoints() > 0
    for mesh in (source_mesh, target_mesh):
        assert triangle_areas(mesh).min() > 0.0
    assert triangle_areas(source_mesh).sum() == pytest.approx(source_area, rel=1e-9)
    assert boundary <= positions(source_mesh)
    assert field(source_mesh, "InputBoundaryPoints") == len(boundary)
    alg = morph(source_mesh, target_mesh, frames=5)
    for t in time_steps(alg):
        alg.UpdateTimeStep(t)
        assert triangle_areas(alg.GetOutput()).min() > 0.0, t
    return source_mesh, target_mesh


def polygon_area(xy):
    xy = np.asarray(xy, dtype=float)
    return 0.5 * abs(float(np.dot(xy[:, 0], np.roll(xy[:, 1], -1)) - np.dot(np.roll(xy[:, 0], -1), xy[:, 1])))


@pytest.mark.parametrize("sides", [3, 7, 40])
def test_regular_polygon_source_as_it_comes(sides):
    """ParaView's Regular Polygon gives its loop twice, as a polygon and as a polyline."""
    polygon = vtkRegularPolygonSource()
    polygon.SetNumberOfSides(sides)
    polygon.SetRadius(1.5)
    polygon.Update()
    shape = polygon.GetOutput()
    assert shape.GetNumberOfPolys() == 1 and shape.GetNumberOfLines() == 1
    xy = vtk_to_numpy(shape.GetPoints().GetData())[:, :2]
    check_pair(shape, square(), polygon_area(xy), positions(shape))


def contour_circle(resolution):
    """The circle of radius 0.3 round (0.5, 0.5) contoured on a resolution x resolution grid of
    the unit square."""
    image = vtkImageData()
    image.SetDimensions(resolution, resolution, 1)
    image.SetSpacing(1.0 / (resolution - 1), 1.0 / (resolution - 1), 1.0)
    y, x = np.mgrid[0:resolution, 0:resolution] / (resolution - 1)
    # Radius 0.3 passes through grid points where the spacing divides 0.3 (e.g. (0.5, 0.2)).
    values = 0.09 - (x - 0.5) ** 2 - (y - 0.5) ** 2
    image.GetPointData().SetScalars(numpy_to_vtk(values.ravel(), deep=1))
    contour = vtkContourFilter()
    contour.SetInputData(image)
    contour.SetValue(0, 0.0)
    contour.Update()
    return contour.GetOutput()


@pytest.mark.parametrize("resolution", [40, 101, 160])
def test_contour_of_an_image(resolution):
    """A circle contoured on a grid: unordered two-point lines, and at grid points the contour
    passes through, zero-length ones (two points at one position)."""
    shape = contour_circle(resolution)
    xy = vtk_to_numpy(shape.GetPoints().GetData())[:, :2]
    distinct = positions(shape)
    if resolution == 101:
        assert len(distinct) < len(xy), "the contour should pass through grid points"
    # The contour's polygon, its points in order of angle round the centre (it is star-shaped).
    ordered = np.array(sorted(distinct, key=lambda p: math.atan2(p[1] - 0.5, p[0] - 0.5)))
    check_pair(shape, square(), polygon_area(ordered), distinct)


def test_quad_mesh_of_an_annulus():
    """vtkDiskSource's quads: the outline is the outer circle and the hole, not the interior
    rings; against a square, the hole opens from a slit."""
    disk = vtkDiskSource()
    disk.SetInnerRadius(0.4)
    disk.SetOuterRadius(1.0)
    disk.SetRadialResolution(3)
    disk.SetCircumferentialResolution(36)
    disk.Update()
    shape = disk.GetOutput()
    xy = vtk_to_numpy(shape.GetPoints().GetData())[:, :2]
    radius = np.linalg.norm(xy, axis=1)
    rims = {tuple(p) for p, r in zip(xy, radius) if abs(r - 1.0) < 1e-6 or abs(r - 0.4) < 1e-6}
    assert len(rims) == 72 < len(positions(shape))
    triangulated = vtkTriangleFilter()
    triangulated.SetInputData(shape)
    triangulated.Update()
    area = triangle_areas(triangulated.GetOutput()).sum()
    check_pair(shape, square(), area, rims)


@pytest.mark.parametrize("strips", [False, True])
def test_triangulated_polygon(strips):
    """A triangulated 30-gon, as triangles or as triangle strips."""
    polygon = vtkRegularPolygonSource()
    polygon.SetNumberOfSides(30)
    polygon.GeneratePolylineOff()
    triangles = vtkTriangleFilter()
    triangles.SetInputConnection(polygon.GetOutputPort())
    last = triangles
    if strips:
        last = vtkStripper()
        last.SetInputConnection(triangles.GetOutputPort())
    last.Update()
    shape = last.GetOutput()
    assert (shape.GetNumberOfStrips() > 0) == strips
    xy = vtk_to_numpy(shape.GetPoints().GetData())[:, :2]
    check_pair(shape, square(), polygon_area(xy), positions(shape))


def test_anchored_interior_point_of_a_mesh_is_an_inner_anchor():
    """A meshed square whose centre point carries an AnchorId: it lands on the vertex of the
    disk's inner anchor with that id."""
    plane = vtkPlaneSource()
    plane.SetResolution(4, 4)
    plane.Update()
    shape = plane.GetOutput()
    xy = vtk_to_numpy(shape.GetPoints().GetData())[:, :2]
    centre = int(np.argmin(np.linalg.norm(xy, axis=1)))
    anchors = vtkIntArray()
    anchors.SetName("AnchorId")
    for p in range(shape.GetNumberOfPoints()):
        anchors.InsertNextValue(5 if p == centre else -1)
    shape.GetPointData().AddArray(anchors)

    points, polys, verts = vtkPoints(), vtkCellArray(), vtkCellArray()
    points.SetDataTypeToDouble()
    polys.InsertNextCell(24, [points.InsertNextPoint(0.8 * math.cos(a), 0.8 * math.sin(a), 0.0)
                              for a in np.linspace(0, 2 * math.pi, 24, endpoint=False)])
    verts.InsertNextCell(1, [points.InsertNextPoint(0.2, -0.1, 0.0)])
    disk = vtkPolyData()
    disk.SetPoints(points)
    disk.SetPolys(polys)
    disk.SetVerts(verts)
    disk_anchors = vtkIntArray()
    disk_anchors.SetName("AnchorId")
    for p in range(25):
        disk_anchors.InsertNextValue(5 if p == 24 else -1)
    disk.GetPointData().AddArray(disk_anchors)

    rim = {tuple(p) for p in xy if max(abs(p[0]), abs(p[1])) > 0.5 - 1e-9}
    source_mesh, target_mesh = check_pair(shape, disk, 1.0, rim)
    ids = list(vtk_to_numpy(source_mesh.GetPointData().GetArray("AnchorId")))
    vertex = ids.index(5)
    assert tuple(vtk_to_numpy(source_mesh.GetPoints().GetData())[vertex, :2]) == tuple(xy[centre])
    assert tuple(vtk_to_numpy(target_mesh.GetPoints().GetData())[vertex, :2]) == (0.2, -0.1)


def pixel_grid(cells_x, cells_y, extra_cell=None):
    """An unstructured grid of cells_x by cells_y unit pixels (VTK_PIXEL: points in rows)."""
    grid = vtkUnstructuredGrid()
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for j in range(cells_y + 1):
        for i in range(cells_x + 1):
            points.InsertNextPoint(i, j, 0.0)
    grid.SetPoints(points)
    for j in range(cells_y):
        for i in range(cells_x):
            a = j * (cells_x + 1) + i
            grid.InsertNextCell(VTK_PIXEL, 4, [a, a + 1, a + cells_x + 1, a + cells_x + 2])
    if extra_cell:
        grid.InsertNextCell(*extra_cell)
    return grid


def test_unstructured_grid_of_pixels():
    """Pixels number their points in rows, not round: read so, the 3 x 2 grid is a rectangle."""
    grid = pixel_grid(3, 2)
    rim = {(float(x), float(y)) for x in range(4) for y in range(3) if x in (0, 3) or y in (0, 2)}
    check_pair(grid, square(), 6.0, rim)


def test_cells_without_an_outline_are_refused():
    grid = pixel_grid(2, 2, (VTK_QUADRATIC_TRIANGLE, 6, [0, 1, 3, 0, 1, 3]))
    with pytest.raises(MorphError, match=r"has a non-linear or other cell \(cell 4\)"):
        isomorphic_meshes(grid, square())


@pytest.mark.parametrize("normal", [0, 1])
def test_shapes_in_other_coordinate_planes(data, normal):
    """Letters in a plane of constant x or y mesh as in the plane z = 0, read along that plane's
    axes ((y, z) or (z, x)): the same triangles, each mesh in its own input's plane."""
    from strainmorph import read_mesh

    def in_plane(shape, offset):
        copy = vtkPolyData()
        copy.DeepCopy(shape)
        xy = vtk_to_numpy(shape.GetPoints().GetData())[:, :2].astype(float)
        xyz = np.full((len(xy), 3), offset)
        xyz[:, (normal + 1) % 3], xyz[:, (normal + 2) % 3] = xy[:, 0], xy[:, 1]
        points = vtkPoints()
        points.SetData(numpy_to_vtk(xyz, deep=1))
        copy.SetPoints(points)
        return copy

    source, target = read_mesh(data / "letter_A.vtp"), read_mesh(data / "letter_D.vtp")
    flat = isomorphic_meshes(source, target, threads=1)
    turned = isomorphic_meshes(in_plane(source, -2.0), in_plane(target, 3.0), threads=1)
    axes = [(normal + 1) % 3, (normal + 2) % 3]
    for mesh, expected, offset in zip(turned, flat, (-2.0, 3.0)):
        xyz = vtk_to_numpy(mesh.GetPoints().GetData())
        assert np.array_equal(xyz[:, axes], vtk_to_numpy(expected.GetPoints().GetData())[:, :2])
        assert np.all(xyz[:, normal] == offset)
        assert np.array_equal(vtk_to_numpy(mesh.GetPolys().GetConnectivityArray()),
                              vtk_to_numpy(expected.GetPolys().GetConnectivityArray()))


def test_clean_tolerance_merges_crowded_contour_points():
    """A contour whose points crowd where it passes near grid points: merged within a tenth of a
    pixel first, its mesh keeps only input points on its boundary, fewer of them, and no
    sharper a smallest angle than when every point is kept."""
    shape = contour_circle(120)
    target = square()
    kept, _ = isomorphic_meshes(shape, target)
    diagonal = math.dist(shape.GetBounds()[0:4:2], shape.GetBounds()[1:4:2])
    cleaned, _ = isomorphic_meshes(shape, target, clean_tolerance=0.1 / 119 / diagonal)
    inputs = positions(shape)
    boundary = field(cleaned, "InputBoundaryPoints")
    assert boundary < len(inputs) == field(kept, "InputBoundaryPoints")
    vertices = positions(cleaned)
    assert sum(p in vertices for p in inputs) == boundary  # the points kept are input points
    assert field(cleaned, "MinimumAngle") >= field(kept, "MinimumAngle")
    with pytest.raises(MorphError, match="clean tolerance must be in"):
        isomorphic_meshes(shape, target, clean_tolerance=-1.0)
