"""vtkStrainInterpolationMorph from Python: time steps, arrays, endpoints, cache, bad input."""
import math
import random

import numpy as np
import pytest
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkIntArray, vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_LINE, vtkPolyData, vtkUnstructuredGrid
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as SDDP
from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter

from strainmorph import MorphError, morph, read_mesh, time_steps, vtkStrainInterpolationMorph


def points_of(data):
    return vtk_to_numpy(data.GetPoints().GetData()).copy()


def diagonal(xyz):
    return float(np.linalg.norm(xyz.max(axis=0) - xyz.min(axis=0)))


def frame(alg, t):
    assert alg.UpdateTimeStep(t)
    out = vtkUnstructuredGrid()
    out.DeepCopy(alg.GetOutput())
    return out


@pytest.fixture
def bar(data):
    return read_mesh(data / "bar_source.vtu"), read_mesh(data / "bar_target.vtu")


def test_publishes_uniform_time_steps_and_range(bar):
    alg = morph(*bar, frames=11)
    times = time_steps(alg)
    assert times == pytest.approx([k / 10 for k in range(11)], abs=1e-15)
    assert list(alg.GetOutputInformation(0).Get(SDDP.TIME_RANGE())) == [0.0, 1.0]


def test_walks_all_steps_with_arrays_and_exact_endpoints(bar):
    source, target = bar
    alg = vtkStrainInterpolationMorph()
    alg.SetInputData(0, source)
    alg.SetTargetData(target)
    times = time_steps(alg)
    assert len(times) == 31
    scale = diagonal(points_of(source))
    factorizations = iterative = 0
    for t in times:
        out = frame(alg, t)
        assert alg.GetOutputDataObject(0).GetInformation().Get(out.DATA_TIME_STEP()) == t
        assert out.GetNumberOfCells() == source.GetNumberOfCells()
        for name in ("epsilon_x", "epsilon_y", "gamma_xy"):
            assert out.GetCellData().GetArray(name).GetNumberOfTuples() == source.GetNumberOfCells()
        displacement = vtk_to_numpy(out.GetPointData().GetArray("Displacement"))
        assert np.allclose(points_of(source) + displacement, points_of(out), atol=1e-12 * scale)
        fields = out.GetFieldData()
        assert fields.GetArray("Time").GetValue(0) == t
        assert fields.GetArray("Converged").GetValue(0) == 1
        assert fields.GetArray("ReferencePointIds").GetNumberOfTuples() == 2
        assert fields.GetArray("NewtonIterations").GetValue(0) >= 0
        assert fields.GetArray("Residual").GetValue(0) >= 0.0
        factorizations += fields.GetArray("Factorizations").GetValue(0)
        iterative += fields.GetArray("ConjugateGradientIterations").GetValue(0)
    # The factorization is kept across frames: most steps are solved iteratively with it.
    assert iterative > 0
    assert factorizations < len(times) - 2
    assert np.abs(points_of(frame(alg, 0.0)) - points_of(source)).max() <= 1e-9 * scale
    assert np.abs(points_of(frame(alg, 1.0)) - points_of(target)).max() <= 1e-9 * scale
    strain_end = frame(alg, 1.0).GetCellData().GetArray("epsilon_x")
    assert np.abs(vtk_to_numpy(frame(alg, 0.0).GetCellData().GetArray("epsilon_x"))).max() < 1e-12
    assert np.abs(vtk_to_numpy(strain_end)).max() > 0.05  # the bend stretches and compresses


def cell_areas(data):
    areas = []
    for c in range(data.GetNumberOfCells()):
        ids = data.GetCell(c).GetPointIds()
        xy = np.array([data.GetPoint(ids.GetId(k))[:2] for k in range(ids.GetNumberOfIds())])
        x, y = xy[:, 0], xy[:, 1]
        areas.append(0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)))
    return np.array(areas)


def test_strain_mismatch_and_area_ratio_arrays(bar):
    """The mismatch is the cell's share of W as a strain; the area ratio is against the source."""
    source, target = bar
    source_areas = cell_areas(source)
    frames = {}
    for method in ("strain-field", "linear-vertex"):
        alg = morph(source, target, frames=11, method=method)
        frames[method] = {t: frame(alg, t) for t in (0.0, 0.5, 1.0)}
    for method, by_time in frames.items():
        for t, out in by_time.items():
            mismatch = vtk_to_numpy(out.GetCellData().GetArray("strain_mismatch"))
            ratio = vtk_to_numpy(out.GetCellData().GetArray("area_ratio"))
            assert len(mismatch) == len(ratio) == source.GetNumberOfCells()
            assert np.allclose(ratio, cell_areas(out) / source_areas, rtol=1e-12, atol=1e-12)
            residual = out.GetFieldData().GetArray("Residual").GetValue(0)
            assert 0.5 * float(np.sum(source_areas * mismatch**2)) == pytest.approx(residual, rel=1e-6, abs=1e-24)
            if t in (0.0, 1.0):
                assert mismatch.max() < 1e-12
    middle = {method: vtk_to_numpy(frames[method][0.5].GetCellData().GetArray("strain_mismatch"))
              for method in frames}
    # Linear vertex interpolation folds the bent bar's inner cells: far from its strain field.
    assert middle["linear-vertex"].mean() > 100 * middle["strain-field"].mean()


def test_random_order_equals_sequential_and_never_resolves(bar):
    sequential = morph(*bar, frames=13)
    times = time_steps(sequential)
    expected = [points_of(frame(sequential, t)) for t in times]
    solves = sequential.GetNumberOfFrameSolves()
    assert solves == len(times) - 2

    shuffled = morph(*bar, frames=13)
    order = list(range(len(times)))
    random.Random(4).shuffle(order)
    for k in order:
        assert np.array_equal(points_of(frame(shuffled, times[k])), expected[k])
    assert shuffled.GetNumberOfFrameSolves() == solves
    for k in reversed(order):
        frame(shuffled, times[k])
    assert shuffled.GetNumberOfFrameSolves() == solves


@pytest.mark.parametrize("threads", [2, 3, 0])
def test_threads_solve_all_frames_at_once_within_the_tolerance(bar, threads):
    from vtkmodules.vtkCommonCore import vtkCommand

    sequential = morph(*bar, frames=13)
    times = time_steps(sequential)
    expected = [points_of(frame(sequential, t)) for t in times]
    alg = morph(*bar, frames=13, threads=threads)
    assert alg.GetNumberOfThreads() == threads
    seen = []
    alg.AddObserver(vtkCommand.ProgressEvent, lambda caller, _event: seen.append(caller.GetProgress()))
    first = points_of(frame(alg, times[1]))
    # The first request solved every frame, the first block as the sequential run does.
    assert alg.GetNumberOfFrameSolves() == len(times) - 2
    assert np.array_equal(first, expected[1])
    assert seen == sorted(seen) and seen[-1] == 1.0
    scale = diagonal(expected[0])
    for t, positions in zip(times, expected):
        assert np.abs(points_of(frame(alg, t)) - positions).max() <= 1e-5 * scale, t
    assert alg.GetNumberOfFrameSolves() == len(times) - 2


def test_time_between_steps_gets_its_own_frame(bar):
    alg = morph(*bar, frames=5)
    between = frame(alg, 0.3)
    assert between.GetFieldData().GetArray("Time").GetValue(0) == 0.3
    before, after = points_of(frame(alg, 0.25)), points_of(frame(alg, 0.5))
    mid = points_of(between)
    assert not np.allclose(mid, before) and not np.allclose(mid, after)
    assert np.array_equal(points_of(frame(alg, 0.3)), mid)


def test_progress_events_and_abort(bar, messages):
    from vtkmodules.vtkCommonCore import vtkCommand

    alg = morph(*bar, frames=9)
    seen = []
    abort_at = [3]  # abort once, at the third progress event

    def on_progress(caller, _event):
        seen.append(caller.GetProgress())
        if len(seen) == abort_at[0]:
            caller.SetAbortExecute(1)
            abort_at[0] = -1

    alg.AddObserver(vtkCommand.ProgressEvent, on_progress)
    captured = messages(alg)
    alg.UpdateTimeStep(7 / 8)
    assert alg.GetOutput().GetNumberOfPoints() == 0
    assert any("aborted" in w for w in captured.warnings)
    solved_before_abort = alg.GetNumberOfFrameSolves()
    assert 1 <= solved_before_abort < 7
    alg.SetAbortExecute(0)
    seen.clear()
    assert alg.UpdateTimeStep(7 / 8)  # asked again: carries on from the frames kept
    assert alg.GetNumberOfFrameSolves() == 7
    assert alg.GetOutput().GetNumberOfPoints() > 0
    assert seen and seen[-1] == 1.0


def test_option_change_drops_the_cache(bar):
    alg = morph(*bar, frames=7)  # the default, PrincipalStretch
    principal = points_of(frame(alg, 0.5))
    alg.SetInterpolationToLinear()
    linear = points_of(frame(alg, 0.5))
    assert alg.GetNumberOfFrameSolves() == 3  # steps 1..3 solved again from scratch
    assert not np.allclose(linear, principal)
    alg.SetInterpolationToPrincipalStretch()
    assert np.array_equal(points_of(frame(alg, 0.5)), principal)


def test_input_change_drops_the_cache(bar):
    source, target = bar
    alg = morph(source, target, frames=5)
    first = points_of(frame(alg, 0.5))
    moved = vtkUnstructuredGrid()
    moved.DeepCopy(target)
    xyz = points_of(moved)
    xyz[:, 0] += 10.0
    moved.GetPoints().SetData(numpy_to_vtk(xyz, deep=True))
    alg.SetInputData(1, moved)
    second = points_of(frame(alg, 0.5))
    assert np.allclose(second[:, 0], first[:, 0] + 5.0, atol=1e-9)  # half the translation


def test_polydata_inputs_and_passed_arrays(bar):
    source, target = bar
    ids = vtkIntArray()
    ids.SetName("Label")
    for p in range(source.GetNumberOfPoints()):
        ids.InsertNextValue(p * 3)
    source.GetPointData().AddArray(ids)

    def as_polydata(grid):
        geometry = vtkGeometryFilter()
        geometry.SetInputData(grid)
        geometry.MergingOff()
        geometry.Update()
        return geometry.GetOutput()

    grid_alg = morph(source, target, frames=5)
    poly_alg = morph(as_polydata(source), as_polydata(target), frames=5)
    a, b = frame(grid_alg, 0.5), frame(poly_alg, 0.5)
    assert np.allclose(points_of(a), points_of(b), atol=1e-12)
    labels = vtk_to_numpy(a.GetPointData().GetArray("Label"))
    assert list(labels) == [p * 3 for p in range(source.GetNumberOfPoints())]


def test_arrays_of_both_inputs_go_from_one_to_the_other(bar):
    """An array that both meshes have (by name, type and size) goes linearly from the source's
    values to the target's, exactly each at its end, integers switching half-way; the source's
    other arrays, and arrays whose shapes differ, are passed through; the active scalars stay."""
    source, target = bar
    rng = np.random.default_rng(5)
    temperature = {mesh: rng.uniform(-5, 5, size=(mesh.GetNumberOfPoints(), 2)) for mesh in bar}
    for mesh in bar:
        array = numpy_to_vtk(temperature[mesh], deep=1)
        array.SetName("Temperature")
        mesh.GetPointData().AddArray(array)
        mesh.GetPointData().SetActiveScalars("Temperature")
    for mesh, (material, width) in ((source, (1, 1)), (target, (7, 3))):
        labels = numpy_to_vtk(np.full(mesh.GetNumberOfCells(), material, dtype=np.int32), deep=1)
        labels.SetName("Material")
        mesh.GetCellData().AddArray(labels)
        misfit = numpy_to_vtk(np.full((mesh.GetNumberOfCells(), width), float(material)), deep=1)
        misfit.SetName("Thickness")  # one component in the source, three in the target
        mesh.GetCellData().AddArray(misfit)
    alg = morph(source, target, frames=5)
    for t in (0.0, 0.25, 0.5, 0.8, 1.0):
        out = frame(alg, t)
        mixed = vtk_to_numpy(out.GetPointData().GetArray("Temperature"))
        expected = (1 - t) * temperature[source] + t * temperature[target]
        assert np.allclose(mixed, expected, rtol=0, atol=1e-12), t
        assert out.GetPointData().GetScalars().GetName() == "Temperature"
        material = vtk_to_numpy(out.GetCellData().GetArray("Material"))
        assert set(material) == {1 if t < 0.5 else 7}, t
        assert out.GetCellData().GetArray("Material").GetDataType() == source.GetCellData().GetArray("Material").GetDataType()
        assert out.GetCellData().GetArray("Thickness").GetNumberOfComponents() == 1
    assert np.array_equal(vtk_to_numpy(frame(alg, 0.0).GetPointData().GetArray("Temperature")), temperature[source])
    assert np.array_equal(vtk_to_numpy(frame(alg, 1.0).GetPointData().GetArray("Temperature")), temperature[target])


def in_plane(mesh, normal, offset):
    """A copy of an xy mesh in the plane of constant world axis normal (at offset), its x and y
    along the axes the filters read there: (z, x) for constant y, (y, z) for constant x."""
    copy = grid_copy(mesh)
    xy = points_of(mesh)[:, :2].astype(float)
    xyz = np.full((len(xy), 3), float(offset))
    xyz[:, (normal + 1) % 3], xyz[:, (normal + 2) % 3] = xy[:, 0], xy[:, 1]
    copy.GetPoints().SetData(numpy_to_vtk(xyz, deep=True))
    return copy


@pytest.mark.parametrize("normal", [0, 1])
def test_meshes_in_other_coordinate_planes(bar, normal):
    """The bar in a plane of constant x or y, moving from offset 5 to 7 across it: each frame is
    the xy morph's frame in that plane's axes, bit for bit, at the interpolated offset, and the
    Displacement says so."""
    source, target = bar
    flat = morph(source, target, frames=5)
    turned = morph(in_plane(source, normal, 5.0), in_plane(target, normal, 7.0), frames=5)
    axes = [(normal + 1) % 3, (normal + 2) % 3]
    for t in time_steps(flat):
        expected, got = points_of(frame(flat, t)), frame(turned, t)
        xyz = points_of(got)
        assert np.array_equal(xyz[:, axes], expected[:, :2]), t
        assert np.all(xyz[:, normal] == (1 - t) * 5.0 + t * 7.0), t
        displacement = vtk_to_numpy(got.GetPointData().GetArray("Displacement"))
        assert np.allclose(displacement[:, normal], 2.0 * t, rtol=0, atol=1e-15)
        strain = vtk_to_numpy(got.GetCellData().GetArray("epsilon_x"))
        assert np.array_equal(strain, vtk_to_numpy(frame(flat, t).GetCellData().GetArray("epsilon_x")))


def test_quad_mesh_morphs(data):
    alg = morph(read_mesh(data / "bar_quad_source.vtu"), read_mesh(data / "bar_quad_target.vtu"))
    for t in time_steps(alg):
        out = frame(alg, t)
        assert out.GetFieldData().GetArray("Converged").GetValue(0) == 1
        assert out.GetCellType(0) == 9  # VTK_QUAD kept


def test_principal_stretch_does_not_depend_on_reference_points(bar):
    automatic = morph(*bar, frames=5, interpolation="principal-stretch", tolerance=1e-10)
    chosen = morph(*bar, frames=5, interpolation="principal-stretch", tolerance=1e-10, reference=(1, 30))
    for t in (0.25, 0.5, 0.75):
        p, q = points_of(frame(automatic, t))[:, :2], points_of(frame(chosen, t))[:, :2]
        p, q = p - p.mean(axis=0), q - q.mean(axis=0)
        angle = math.atan2((q[:, 0] * p[:, 1] - q[:, 1] * p[:, 0]).sum(), (q * p).sum())
        rotation = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
        assert np.abs(q @ rotation.T - p).max() < 1e-7


# ---- bad input: each produces its own error and an empty output -------------------------------

def grid_copy(mesh):
    copy = vtkUnstructuredGrid()
    copy.DeepCopy(mesh)
    return copy


def set_point(mesh, index, xyz):
    points = points_of(mesh)
    points[index] = xyz
    mesh.GetPoints().SetData(numpy_to_vtk(points, deep=True))


def error_of(source, target, messages, **options):
    alg = morph(source, target, **options)
    captured = messages(alg)
    assert not alg.UpdateTimeStep(0.5)
    assert alg.GetOutput().GetNumberOfPoints() == 0
    assert captured.errors, "no error reported"
    return captured.errors[0]


def test_bad_point_counts(bar, messages):
    source, target = bar
    smaller = vtkUnstructuredGrid()
    points = vtkPoints()
    for p in range(3):
        points.InsertNextPoint(p, p * p, 0)
    smaller.SetPoints(points)
    smaller.InsertNextCell(5, 3, [0, 1, 2])
    assert "source has 51 points but target has 3" in error_of(source, smaller, messages)


def test_bad_connectivity(bar, data, messages):
    source, _ = bar
    other = grid_copy(read_mesh(data / "bar_target.vtu"))
    ids = other.GetCells().GetConnectivityArray()
    first, second = ids.GetValue(0), ids.GetValue(1)
    ids.SetValue(0, second)
    ids.SetValue(1, first)
    other.Modified()
    assert "cell 0 has different points in source and target" in error_of(source, other, messages)


def test_bad_cell_type(bar, messages):
    source, target = bar
    source, target = grid_copy(source), grid_copy(target)
    for mesh in (source, target):
        mesh.InsertNextCell(VTK_LINE, 2, [0, 1])
    assert "unsupported cell type: cell 64 is a line" in error_of(source, target, messages)


def test_bad_degenerate_cell(bar, messages):
    source, target = bar
    target = grid_copy(target)
    cell = target.GetCell(0)
    a, b, c = (cell.GetPointId(k) for k in range(3))
    xyz = points_of(target)
    set_point(target, c, (xyz[a] + xyz[b]) / 2)
    assert "degenerate" in error_of(source, target, messages)


def test_bad_mirrored_target(bar, messages):
    source, target = bar
    target = grid_copy(target)
    xyz = points_of(target)
    xyz[:, 0] *= -1
    target.GetPoints().SetData(numpy_to_vtk(xyz, deep=True))
    assert "every cell is reversed (mirrored) between source and target" in error_of(source, target, messages)


def test_bad_non_finite(bar, messages):
    source, target = bar
    target = grid_copy(target)
    set_point(target, 7, (float("nan"), 0.0, 0.0))
    assert "target point 7 has a non-finite coordinate" in error_of(source, target, messages)


def test_bad_non_planar(bar, messages):
    source, target = bar
    source = grid_copy(source)
    set_point(source, 3, (1.5, -0.5, 0.25))
    assert "source mesh is not planar" in error_of(source, target, messages)


def test_bad_planes(bar, messages):
    source, target = bar
    error = error_of(in_plane(source, 1, 0.0), target, messages)
    assert "source mesh lies in a plane of constant y but the target in one of constant z" in error
    tilted = grid_copy(source)
    xyz = points_of(source).astype(float)
    xyz[:, 2] = 0.1 * xyz[:, 0]
    tilted.GetPoints().SetData(numpy_to_vtk(xyz, deep=True))
    assert "source mesh is not planar: its points span x [0, 8]" in error_of(tilted, target, messages)


def test_bad_reference_ids(bar, messages):
    assert "reference point id 51 is out of range" in error_of(*bar, messages, reference=(0, 51))
    assert "A and B are the same point" in error_of(*bar, messages, reference=(4, 4))


def test_bad_options(bar, messages):
    assert "NumberOfTimeSteps must be at least 2" in error_of(*bar, messages, frames=1)
    assert "Tolerance must be a positive number" in error_of(*bar, messages, tolerance=0.0)
    with pytest.raises(MorphError, match="threads must be 0"):
        morph(*bar, threads=-1)
    alg = morph(*bar)
    alg.SetInterpolation(7)
    captured = messages(alg)
    assert not alg.UpdateTimeStep(0.5)
    assert "Interpolation must be 0 (Linear)" in captured.errors[0]


def test_missing_target(bar, messages):
    alg = vtkStrainInterpolationMorph()
    alg.SetInputData(0, bar[0])
    captured = messages(alg)
    alg.UpdateTimeStep(0.5)
    assert alg.GetOutput().GetNumberOfPoints() == 0
