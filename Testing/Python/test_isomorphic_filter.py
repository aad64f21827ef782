"""vtkIsomorphicMeshFilter from Python: letter outlines to isomorphic meshes, then a morph."""
import math

import numpy as np
import pytest
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkIntArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

from strainmorph import morph, read_mesh, time_steps, vtkIsomorphicMeshFilter, with_inner_anchors


def triangles_of(mesh):
    return vtk_to_numpy(mesh.GetPolys().GetConnectivityArray()).reshape(-1, 3)


def areas(mesh):
    xy = vtk_to_numpy(mesh.GetPoints().GetData())[:, :2]
    t = triangles_of(mesh)
    a, b, c = xy[t[:, 0]], xy[t[:, 1]], xy[t[:, 2]]
    return 0.5 * ((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0])


def loop_points(shape):
    return vtk_to_numpy(shape.GetPoints().GetData())[:, :2]


def shape_area(shape):
    total = 0.0
    polys = shape.GetPolys()
    polys.InitTraversal()
    xy = loop_points(shape)
    from vtkmodules.vtkCommonCore import vtkIdList
    ids = vtkIdList()
    signed = []
    while polys.GetNextCell(ids):
        p = xy[[ids.GetId(k) for k in range(ids.GetNumberOfIds())]]
        signed.append(0.5 * float(np.dot(p[:, 0], np.roll(p[:, 1], -1)) - np.dot(np.roll(p[:, 0], -1), p[:, 1])))
    outer = max(signed, key=abs)
    return abs(outer) - sum(abs(s) for s in signed if s is not outer)


def mesh_pair(data, a, b, edge_length=0.0):
    source, target = read_mesh(data / f"letter_{a}.vtp"), read_mesh(data / f"letter_{b}.vtp")
    alg = vtkIsomorphicMeshFilter()
    alg.SetInputData(0, source)
    alg.SetTargetData(target)
    alg.SetTargetEdgeLength(edge_length)
    alg.Update()
    return source, target, alg.GetOutput(0), alg.GetOutput(1)


def check_isomorphic(source, target, source_mesh, target_mesh):
    """Same points and triangles, valid in both, the shapes covered, boundary points kept."""
    assert source_mesh.GetNumberOfPoints() == target_mesh.GetNumberOfPoints() > 0
    assert np.array_equal(triangles_of(source_mesh), triangles_of(target_mesh))
    for shape, mesh in ((source, source_mesh), (target, target_mesh)):
        assert areas(mesh).min() > 0.0
        assert areas(mesh).sum() == pytest.approx(shape_area(shape), rel=1e-9)
        vertices = {tuple(p) for p in loop_points(mesh)}
        assert all(tuple(p) in vertices for p in loop_points(shape)), "an input boundary point moved"
        fields = mesh.GetFieldData()
        assert fields.GetArray("InputBoundaryPoints").GetValue(0) == shape.GetNumberOfPoints()
        assert fields.GetArray("Triangles").GetValue(0) == mesh.GetNumberOfCells()
        assert fields.GetArray("SteinerPoints").GetValue(0) == mesh.GetNumberOfPoints() - shape.GetNumberOfPoints()
        assert mesh.GetPointData().GetArray("AnchorId") is not None
        assert mesh.GetCellData().GetArray("PatchId") is not None


def mean_edge_length(mesh):
    xy = vtk_to_numpy(mesh.GetPoints().GetData())[:, :2]
    t = triangles_of(mesh)
    return float(np.mean([np.linalg.norm(xy[t[:, k]] - xy[t[:, (k + 1) % 3]], axis=1).mean() for k in range(3)]))


# Every ordered pair of the sample letters, with 0 (C, S, Z), 1 (A, D, O, P) or 2 (B) holes.
LETTERS = "ABCDOPSZ"
EVERY_PAIR = [(a, b) for a in LETTERS for b in LETTERS if a != b] + [("B", "B")]


def hole_count(shape):
    return shape.GetNumberOfPolys() + shape.GetNumberOfLines() - 1


@pytest.mark.parametrize("a,b", EVERY_PAIR)
def test_letter_pairs_give_valid_isomorphic_meshes(data, a, b):
    """Valid, isomorphic, covering both letters; where the hole counts differ, the missing holes
    are slits: boundary points the shape did not have, and no area lost."""
    source, target, source_mesh, target_mesh = mesh_pair(data, a, b)
    check_isomorphic(source, target, source_mesh, target_mesh)
    holes = max(hole_count(source), hole_count(target))
    for shape, mesh in ((source, source_mesh), (target, target_mesh)):
        areas = boundary_loop_areas(mesh)
        assert len(areas) == holes + 1
        slits = [area for area in areas if abs(area) < 1e-9 * max(areas)]
        assert len(slits) == holes - hole_count(shape)


@pytest.mark.parametrize("a,b", [("A", "B"), ("B", "A"), ("O", "C"), ("C", "O")])
def test_slit_pairs_within_the_point_budget(data, a, b):
    """Pairs reconciled by a slit stay within the point budget, 2 x (source + target boundary
    points), with the slit where its hole lands (A -> B took 925 points for 232 while a placement
    bug put the slit in A's far corner); no triangle changes its share of the area a hundredfold."""
    source, target, source_mesh, target_mesh = mesh_pair(data, a, b)
    check_isomorphic(source, target, source_mesh, target_mesh)
    budget = 2 * (source.GetNumberOfPoints() + target.GetNumberOfPoints())
    assert source_mesh.GetNumberOfPoints() <= budget
    shares = []
    for mesh in (source_mesh, target_mesh):
        xy = vtk_to_numpy(mesh.GetPoints().GetData())[:, :2]
        t = triangles_of(mesh)
        e1, e2 = xy[t[:, 1]] - xy[t[:, 0]], xy[t[:, 2]] - xy[t[:, 0]]
        area = 0.5 * (e1[:, 0] * e2[:, 1] - e1[:, 1] * e2[:, 0])
        shares.append(area / area.sum())
    assert np.abs(np.log(shares[1] / shares[0])).max() < np.log(100.0)


@pytest.mark.parametrize("a,b", [("S", "Z"), ("Z", "S"), ("C", "B"), ("B", "C")])
def test_overlaid_pairs_collapse_into_the_point_budget(data, a, b):
    """Pairs whose patches need overlays stay within the point budget: when the overlays' own
    points do not collapse far enough, any interior point may go, on the same terms (every
    triangle valid in both meshes, no star's smallest angle lower). They took 676, 830, 575 and
    567 points for budgets of 316, 316, 406 and 406 while only overlay points collapsed."""
    source, target, source_mesh, target_mesh = mesh_pair(data, a, b)
    check_isomorphic(source, target, source_mesh, target_mesh)
    budget = 2 * (source.GetNumberOfPoints() + target.GetNumberOfPoints())
    assert source_mesh.GetNumberOfPoints() <= budget


@pytest.mark.parametrize("a,b", [("B", "S"), ("D", "B"), ("P", "S"), ("Z", "A")])
def test_untangled_pairs_stay_within_the_point_budget(data, a, b):
    """Where the mean-value maps fold a patch's triangles, moving interior points into their
    stars' kernels repairs most folds; only the rest need new points. Repairing by new points
    alone took 648, 374, 593 and 51 points for budgets of 506, 318, 408 and 42."""
    source, target, source_mesh, target_mesh = mesh_pair(data, a, b)
    check_isomorphic(source, target, source_mesh, target_mesh)
    budget = 2 * (source.GetNumberOfPoints() + target.GetNumberOfPoints())
    assert source_mesh.GetNumberOfPoints() <= budget


def boundary_loop_areas(mesh):
    """Signed areas of the loops of edges that only one triangle has."""
    xy = vtk_to_numpy(mesh.GetPoints().GetData())[:, :2]
    edges = {(int(t[k]), int(t[(k + 1) % 3])) for t in triangles_of(mesh) for k in range(3)}
    following = {a: b for a, b in edges if (b, a) not in edges}
    areas = []
    while following:
        start, area = next(iter(following)), 0.0
        v = start
        while True:
            w = following.pop(v)
            area += 0.5 * (xy[v, 0] * xy[w, 1] - xy[w, 0] * xy[v, 1])
            v = w
            if v == start:
                break
        areas.append(area)
    return areas


@pytest.mark.parametrize("a,b", [("O", "D"), ("C", "S"), ("A", "P"), ("S", "Z")])
@pytest.mark.parametrize("fraction", [0.04, 0.01, 0.005])
def test_finer_requested_densities_are_reached(data, a, b, fraction):
    """A target edge length of a fraction of the letter height: valid isomorphic meshes whose
    edges are that long on average: the automatic meshes split into four until they are (their
    mean edge then between 1/sqrt(2) and sqrt(2) times the length asked, which the optimization
    afterwards shifts a little), or, when the automatic meshes are already about as fine, meshes
    no coarser than the length asked or the automatic ones."""
    source, target, source_mesh, target_mesh = mesh_pair(data, a, b)
    bounds = source.GetBounds()
    requested = fraction * (bounds[3] - bounds[2])
    fine = mesh_pair(data, a, b, requested)
    check_isomorphic(*fine)
    automatic = max(mean_edge_length(source_mesh), mean_edge_length(target_mesh))
    reached = max(mean_edge_length(fine[2]), mean_edge_length(fine[3]))
    if automatic > math.sqrt(2.0) * requested:
        assert 0.5 * requested < reached <= 1.5 * requested
        assert fine[2].GetNumberOfPoints() > source_mesh.GetNumberOfPoints()
    else:
        assert reached <= max(2.0 * requested, automatic)


def test_frames_the_source_side_cannot_reach_are_reached_from_the_target(data):
    """A -> D: every frame stays within 0.1 of its strain target (W). Continued from the source
    alone against the bare corner-area bound, the frames from t = 0.5 on stopped at a cell they
    may not invert, with W up to 18; the continuation back from the target (the better of the
    two kept) and now the corner-area barrier each bring them there."""
    _, _, source_mesh, target_mesh = mesh_pair(data, "A", "D")
    alg = morph(source_mesh, target_mesh, frames=11)
    residuals = []
    for t in time_steps(alg):
        alg.UpdateTimeStep(t)
        residuals.append(alg.GetOutput().GetFieldData().GetArray("Residual").GetValue(0))
    assert max(residuals) < 0.1, residuals


def test_subdivided_meshes_morph_without_inverting(data):
    source, target, source_mesh, target_mesh = mesh_pair(data, "O", "D")
    bounds = source.GetBounds()
    _, _, fine_source, fine_target = mesh_pair(data, "O", "D", 0.01 * (bounds[3] - bounds[2]))
    alg = morph(fine_source, fine_target, frames=6)
    for t in time_steps(alg):
        alg.UpdateTimeStep(t)
        frame = alg.GetOutput()
        assert frame.GetFieldData().GetArray("Converged").GetValue(0) == 1, t
        xy = vtk_to_numpy(frame.GetPoints().GetData())[:, :2]
        tri = vtk_to_numpy(frame.GetCells().GetConnectivityArray()).reshape(-1, 3)
        a, b, c = xy[tri[:, 0]], xy[tri[:, 1]], xy[tri[:, 2]]
        assert (((b - a)[:, 0] * (c - a)[:, 1] - (b - a)[:, 1] * (c - a)[:, 0]) > 0).all(), t


@pytest.mark.parametrize("a,b", [("O", "D"), ("P", "O"), ("C", "S"), ("A", "B"), ("O", "C"),
                                 ("A", "P"), ("Z", "A")])
def test_letter_meshes_morph_without_inverting(data, a, b):
    """Every frame keeps every cell valid and converges. Without the corner-area barrier all but
    O -> D had frames that ran into a cell they may not fold and stopped unconverged."""
    _, _, source_mesh, target_mesh = mesh_pair(data, a, b)
    alg = morph(source_mesh, target_mesh, frames=11)
    for t in time_steps(alg):
        alg.UpdateTimeStep(t)
        frame = alg.GetOutput()
        assert frame.GetFieldData().GetArray("Converged").GetValue(0) == 1, t
        xy = vtk_to_numpy(frame.GetPoints().GetData())[:, :2]
        tri = triangles_of(source_mesh)
        p, q, r = xy[tri[:, 0]], xy[tri[:, 1]], xy[tri[:, 2]]
        assert ((q - p)[:, 0] * (r - p)[:, 1] - (q - p)[:, 1] * (r - p)[:, 0]).min() > 0.0


def polygon(*loops, anchors=None, lines=False, verts=()):
    """A polydata of closed loops (lists of (x, y)), as polygons or as polylines."""
    points, cells = vtkPoints(), vtkCellArray()
    anchor_array = vtkIntArray()
    anchor_array.SetName("AnchorId")
    for loop in loops:
        ids = [points.InsertNextPoint(x, y, 0.0) for x, y in loop]
        if lines:
            ids.append(ids[0])
        cells.InsertNextCell(len(ids), ids)
    vert_cells = vtkCellArray()
    for x, y in verts:
        vert_cells.InsertNextCell(1, [points.InsertNextPoint(x, y, 0.0)])
    shape = vtkPolyData()
    shape.SetPoints(points)
    (shape.SetLines if lines else shape.SetPolys)(cells)
    shape.SetVerts(vert_cells)
    if anchors is not None:
        for value in anchors:
            anchor_array.InsertNextValue(value)
        shape.GetPointData().AddArray(anchor_array)
    return shape


SQUARE = [(0, 0), (2, 0), (2, 2), (0, 2)]
DIAMOND = [(1, -1), (3, 1), (1, 3), (-1, 1)]


def error_of(source, target, messages):
    alg = vtkIsomorphicMeshFilter()
    alg.SetInputData(0, source)
    alg.SetTargetData(target)
    captured = messages(alg)
    alg.Update()
    assert alg.GetOutput(0).GetNumberOfPoints() == 0 and alg.GetOutput(1).GetNumberOfPoints() == 0
    assert captured.errors, "no error reported"
    return captured.errors[0]


def test_closed_polylines_and_anchors(messages):
    source = polygon(SQUARE, lines=True, anchors=[7, -1, -1, -1])
    target = polygon(DIAMOND, anchors=[-1, -1, 7, -1])
    alg = vtkIsomorphicMeshFilter()
    alg.SetInputData(0, source)
    alg.SetTargetData(target)
    alg.Update()
    s, t = alg.GetOutput(0), alg.GetOutput(1)
    anchor = list(vtk_to_numpy(s.GetPointData().GetArray("AnchorId"))).index(7)
    assert tuple(loop_points(s)[anchor]) == (0.0, 0.0)
    assert tuple(loop_points(t)[anchor]) == (1.0, 3.0)


def test_bad_shapes(messages):
    good = polygon(SQUARE)
    cases = [
        (polygon([(0, 0), (2, 2), (2, 0), (0, 1.5)]), "boundary intersects itself"),
        (polygon(SQUARE, [(1.5, 1.0), (2.0, 1.5), (1.5, 1.5)]), "loops that touch or cross"),
        (polygon([(0, 0), (1, 1), (1, 0), (0, 1)]), "boundary intersects itself"),
        (polygon(SQUARE, [(5, 5), (6, 5), (6, 6)]), "more than one piece: loop 1 lies outside its outer loop"),
        (polygon([(0, 0), (1, 0)]), "fewer than 3 distinct points"),
        (polygon([(0, 0), (float("nan"), 0), (1, 1)]), "non-finite coordinate"),
        (polygon(SQUARE, verts=[(5.0, 5.0)], anchors=[-1, -1, -1, -1, 3]), "inner anchor outside the shape"),
    ]
    for shape, expected in cases:
        assert expected in error_of(shape, good, messages)


def test_inner_anchors_land_on_one_vertex():
    """Vertex cells with an AnchorId inside the shapes: each is one vertex of both meshes, at its
    exact position in each; the morph carries it from one to the other without folding."""
    disk = [(2 + 1.5 * np.cos(a), 2 + 1.5 * np.sin(a)) for a in np.linspace(0, 2 * np.pi, 40, endpoint=False)]
    inner = {"square": [(1.0, 1.3), (2.9, 2.6)], "disk": [(1.2, 2.4), (3.0, 1.8)]}
    source = polygon([(4 * x, 4 * y) for x, y in SQUARE], verts=inner["square"], anchors=[-1] * 4 + [20, 21])
    target = polygon(disk, verts=inner["disk"], anchors=[-1] * 40 + [20, 21])
    alg = vtkIsomorphicMeshFilter()
    alg.SetInputData(0, source)
    alg.SetTargetData(target)
    alg.Update()
    source_mesh, target_mesh = alg.GetOutput(0), alg.GetOutput(1)
    assert source_mesh.GetNumberOfPoints() > 0
    for mesh in (source_mesh, target_mesh):
        assert areas(mesh).min() > 0.0
    ids = list(vtk_to_numpy(source_mesh.GetPointData().GetArray("AnchorId")))
    for k in range(2):
        v = ids.index(20 + k)
        assert ids.count(20 + k) == 1
        assert tuple(loop_points(source_mesh)[v]) == tuple(loop_points(source)[4 + k])
        assert tuple(loop_points(target_mesh)[v]) == tuple(loop_points(target)[40 + k])
    alg = morph(source_mesh, target_mesh, frames=6)
    for t in time_steps(alg):
        alg.UpdateTimeStep(t)
        xy = vtk_to_numpy(alg.GetOutput().GetPoints().GetData())[:, :2]
        tri = triangles_of(source_mesh)
        p, q, r = xy[tri[:, 0]], xy[tri[:, 1]], xy[tri[:, 2]]
        assert ((q - p)[:, 0] * (r - p)[:, 1] - (q - p)[:, 1] * (r - p)[:, 0]).min() > 0.0, t


def test_inner_anchors_turn_the_boundary_correspondence(data):
    """Inner anchors at the bottom and top of the strokes of O and D, no boundary anchors: the
    alignment that pairs the boundaries weighs the anchors in, so the cuts through them stay
    short in both shapes and the meshes within the point budget. Aligned by the outlines alone,
    the round O's boundary was paired half a turn off; the cuts ran round the ring and the
    meshes took 9,883 points for a budget of 300."""
    inner = {"O": [(3.4, 0.45), (3.4, 6.8)], "D": [(3.2, 0.45), (3.2, 6.85)]}
    shapes = {name: with_inner_anchors(read_mesh(data / f"letter_{name}.vtp"), inner[name], 20) for name in "OD"}
    alg = vtkIsomorphicMeshFilter()
    alg.SetInputData(0, shapes["O"])
    alg.SetTargetData(shapes["D"])
    alg.Update()
    source_mesh, target_mesh = alg.GetOutput(0), alg.GetOutput(1)
    boundary = sum(read_mesh(data / f"letter_{name}.vtp").GetNumberOfPoints() for name in "OD")
    assert 0 < source_mesh.GetNumberOfPoints() <= 2 * boundary
    for mesh in (source_mesh, target_mesh):
        assert areas(mesh).min() > 0.0
    ids = list(vtk_to_numpy(source_mesh.GetPointData().GetArray("AnchorId")))
    for k, name in enumerate("OD"):
        for a in range(2):
            mesh = (source_mesh, target_mesh)[k]
            assert tuple(loop_points(mesh)[ids.index(20 + a)]) == pytest.approx(inner[name][a])


def best_fit_turn(source_mesh, target_mesh):
    """The turn in degrees of the least-squares rotation taking the source mesh's points, about
    their centroid, onto the target mesh's: about the turn of the morph between them."""
    p, q = (loop_points(m) - loop_points(m).mean(axis=0) for m in (source_mesh, target_mesh))
    h = p.T @ q
    return float(np.degrees(np.arctan2(h[0, 1] - h[1, 0], h[0, 0] + h[1, 1])))


def turned_copy(shape, degrees, scale=1.5, offset=(20.0, -7.0)):
    """shape (loops as polygons) turned by degrees about the origin, scaled and moved."""
    c, s = np.cos(np.radians(degrees)), np.sin(np.radians(degrees))
    xy = loop_points(shape) @ np.array([[c, s], [-s, c]]) * scale + np.asarray(offset)
    copy = vtkPolyData()
    copy.DeepCopy(shape)
    points = vtkPoints()
    points.SetDataTypeToDouble()
    for x, y in xy:
        points.InsertNextPoint(x, y, 0.0)
    copy.SetPoints(points)
    return copy


@pytest.mark.parametrize("a,b", [("O", "D"), ("D", "O"), ("A", "O"), ("O", "A")])
def test_shapes_given_upright_are_not_spun(data, a, b):
    """Nearly symmetric shapes fit about as well turned (an O against a D, half a turn round):
    the correspondence is the unturned one, so that the morph does not spin the letter (the
    aligned fit alone turned these pairs by 87-180 degrees)."""
    source, target, source_mesh, target_mesh = mesh_pair(data, a, b)
    check_isomorphic(source, target, source_mesh, target_mesh)
    assert abs(best_fit_turn(source_mesh, target_mesh)) < 30.0


@pytest.mark.parametrize("letter", "PSZ")
@pytest.mark.parametrize("degrees", [90.0, 180.0, -120.0])
def test_a_shape_given_turned_keeps_its_turn(data, letter, degrees):
    """A letter against a turned, scaled and moved copy of itself: the meshes' map is that
    similarity, turn included, whatever the cost of turning in the alignment."""
    source = read_mesh(data / f"letter_{letter}.vtp")
    target = turned_copy(source, degrees)
    alg = vtkIsomorphicMeshFilter()
    alg.SetInputData(0, source)
    alg.SetTargetData(target)
    alg.Update()
    source_mesh, target_mesh = alg.GetOutput(0), alg.GetOutput(1)
    check_isomorphic(source, target, source_mesh, target_mesh)
    turn = best_fit_turn(source_mesh, target_mesh)
    assert abs((turn - degrees + 180.0) % 360.0 - 180.0) < 1.0


def test_open_polyline(messages):
    points, lines = vtkPoints(), vtkCellArray()
    ids = [points.InsertNextPoint(x, y, 0.0) for x, y in SQUARE]
    lines.InsertNextCell(4, ids)  # three edges, never back to the start
    shape = vtkPolyData()
    shape.SetPoints(points)
    shape.SetLines(lines)
    assert "open loop" in error_of(shape, polygon(SQUARE), messages)


def test_bad_anchors(messages):
    assert "anchor id 4 is on the source shape only" in error_of(
        polygon(SQUARE, anchors=[4, -1, -1, -1]), polygon(DIAMOND), messages)
    assert "different order along the boundary" in error_of(
        polygon(SQUARE, anchors=[1, 2, 3, -1]), polygon(DIAMOND, anchors=[1, 3, 2, -1]), messages)


@pytest.mark.parametrize("a,b", [("S", "Z"), ("Z", "A")])
def test_meshing_reports_progress_and_can_be_aborted(data, messages, a, b):
    """S -> Z meshes once, Z -> A (sharp) again with the roles exchanged: the progress rises to
    1 either way."""
    from vtkmodules.vtkCommonCore import vtkCommand

    alg = vtkIsomorphicMeshFilter()
    alg.SetInputData(0, read_mesh(data / f"letter_{a}.vtp"))
    alg.SetInputData(1, read_mesh(data / f"letter_{b}.vtp"))
    seen = []
    alg.AddObserver(vtkCommand.ProgressEvent, lambda caller, _event: seen.append(caller.GetProgress()))
    alg.Update()
    assert alg.GetOutput(0).GetNumberOfPoints() > 0
    assert len(seen) >= 4 and seen == sorted(seen) and seen[-1] == 1.0
    assert any(0.0 < f < 0.95 for f in seen)

    def abort_midway(caller, _event):
        if caller.GetProgress() > 0.0:
            caller.SetAbortExecute(1)

    alg.AddObserver(vtkCommand.ProgressEvent, abort_midway)
    captured = messages(alg)
    alg.Modified()
    alg.Update()
    assert alg.GetOutput(0).GetNumberOfPoints() == 0 and alg.GetOutput(1).GetNumberOfPoints() == 0
    assert captured.errors == [] and any("meshing was aborted" in w for w in captured.warnings)


def test_meshes_over_the_point_budget_are_reported(data, messages):
    """At the automatic density, meshes above the point budget (twice the boundary points of both
    shapes) come with a warning that names their size and smallest angles; meshes within it
    come without. Serif a -> Sans M and Serif g -> Sans 8 exceed it today (518 points for 288,
    1,185 for 690): their holes meet slits in strokes much thinner than the holes."""
    from strainmorph import glyph_polydata

    pairs = [(glyph_polydata("a", "DejaVu Serif"), glyph_polydata("M")),
             (glyph_polydata("g", "DejaVu Serif"), glyph_polydata("8")),
             (read_mesh(data / "letter_C.vtp"), read_mesh(data / "letter_S.vtp"))]
    over = 0
    for source, target in pairs:
        alg = vtkIsomorphicMeshFilter()
        alg.SetInputData(0, source)
        alg.SetInputData(1, target)
        captured = messages(alg)
        alg.Update()
        points = alg.GetOutput(0).GetNumberOfPoints()
        budget = 2 * (source.GetNumberOfPoints() + target.GetNumberOfPoints())
        warned = [w for w in captured.warnings if "more than the automatic density's target" in w]
        assert points > 0 and captured.errors == []
        assert len(warned) == (1 if points > budget else 0)
        if warned:
            over += 1
            assert f"have {points} points" in warned[0] and f"target of {budget}" in warned[0]
    assert over >= 1  # else pick pairs that still exceed the budget


@pytest.mark.parametrize("a,b", [("O", "Z"), ("P", "D")])
def test_sharp_meshes_are_made_again_the_other_way_round(data, a, b):
    """Within the point budget but sharper than 15 degrees, the kept correspondence is meshed
    again with the shapes' roles exchanged in it (the meshing relaxes the target's map from the
    source, not the other way), then the shapes with their roles exchanged: O -> Z and P -> D
    then reach 15 degrees in both meshes (12.0 and 13.4 before)."""
    source, target, source_mesh, target_mesh = mesh_pair(data, a, b)
    check_isomorphic(source, target, source_mesh, target_mesh)
    assert source_mesh.GetNumberOfPoints() <= 2 * (source.GetNumberOfPoints() + target.GetNumberOfPoints())
    for mesh in (source_mesh, target_mesh):
        assert mesh.GetFieldData().GetArray("MinimumAngle").GetValue(0) >= 15.0


def test_meshes_over_the_point_budget_one_way_are_made_the_other_way():
    """The meshing is not symmetric in its two shapes (the target is aligned to the source, and
    its map from the source relaxed): Serif o -> Sans Mono 3 took 525 points for a budget of
    490, 3 -> o 490. Meshes still over the budget are made again with the shapes' roles
    exchanged; here both orders then give the same meshes, within the budget."""
    from strainmorph import glyph_polydata

    o, three = glyph_polydata("o", "DejaVu Serif"), glyph_polydata("3", "DejaVu Sans Mono")
    meshes = {}
    for source, target in ((o, three), (three, o)):
        alg = vtkIsomorphicMeshFilter()
        alg.SetInputData(0, source)
        alg.SetInputData(1, target)
        alg.Update()
        meshes[source] = alg.GetOutput(0), alg.GetOutput(1)
        check_isomorphic(source, target, *meshes[source])
        assert alg.GetOutput(0).GetNumberOfPoints() <= 2 * (source.GetNumberOfPoints() + target.GetNumberOfPoints())
    (o_mesh, three_mesh), (three_back, o_back) = meshes[o], meshes[three]
    for mesh, same in ((o_mesh, o_back), (three_mesh, three_back)):
        assert np.array_equal(vtk_to_numpy(mesh.GetPoints().GetData()), vtk_to_numpy(same.GetPoints().GetData()))
        assert np.array_equal(triangles_of(mesh), triangles_of(same))


COARSE_POLYGONS = {
    "square": [(0, 0), (1, 0), (1, 1), (0, 1)],
    "L": [(0, 0), (2, 0), (2, 0.5), (0.5, 0.5), (0.5, 2), (0, 2)],
    "U": [(0, 0), (2, 0), (2, 2), (1.6, 2), (1.6, 0.4), (0.4, 0.4), (0.4, 2), (0, 2)],
    "T": [(0, 1.6), (0, 2), (2, 2), (2, 1.6), (1.2, 1.6), (1.2, 0), (0.8, 0), (0.8, 1.6)],
    "bar": [(0, 0), (4, 0), (4, 1), (0, 1)],
}


@pytest.mark.parametrize("a,b", [("square", "L"), ("U", "T"), ("bar", "U"), ("H Sans Mono", "z Sans"),
                                 ("W Sans", "W Serif")])
def test_coarse_polygons_reach_the_angle_target(a, b):
    """Polygons of few points, their edges much longer than the automatic interior spacing (the
    automatic lattice is then about as coarse as the edges are long), are meshed again with
    their long edges split: within the point budget, these reach 15 degrees in both meshes
    (14.0, 9.0, 11.3, 7.6 and 8.7 before)."""
    from strainmorph import glyph_polydata, outline_polydata

    def shape(name):
        if name in COARSE_POLYGONS:
            return outline_polydata([COARSE_POLYGONS[name]])
        character, family = name.split(" ", 1)
        return glyph_polydata(character, "DejaVu " + family)

    source, target = shape(a), shape(b)
    alg = vtkIsomorphicMeshFilter()
    alg.SetInputData(0, source)
    alg.SetInputData(1, target)
    alg.Update()
    source_mesh, target_mesh = alg.GetOutput(0), alg.GetOutput(1)
    check_isomorphic(source, target, source_mesh, target_mesh)
    assert source_mesh.GetNumberOfPoints() <= 2 * (source.GetNumberOfPoints() + target.GetNumberOfPoints())
    for mesh in (source_mesh, target_mesh):
        assert mesh.GetFieldData().GetArray("MinimumAngle").GetValue(0) >= 15.0


@pytest.mark.parametrize("a,b", [("A", "B"), ("S", "C")])
def test_meshes_do_not_depend_on_the_threads(data, a, b):
    """A slit pair and a pair without holes: bit-identical meshes on 1 and 2 threads."""
    from strainmorph import MorphError, isomorphic_meshes

    source, target = read_mesh(data / f"letter_{a}.vtp"), read_mesh(data / f"letter_{b}.vtp")
    one, two = isomorphic_meshes(source, target, threads=1), isomorphic_meshes(source, target, threads=2)
    for m1, m2 in zip(one, two):
        assert np.array_equal(vtk_to_numpy(m1.GetPoints().GetData()), vtk_to_numpy(m2.GetPoints().GetData()))
        assert np.array_equal(triangles_of(m1), triangles_of(m2))
    with pytest.raises(MorphError, match="threads must be 0"):
        isomorphic_meshes(source, target, threads=-1)
