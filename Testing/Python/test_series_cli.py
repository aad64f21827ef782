"""write_series round trip and the command line on the sample data and on bad input."""
import os
import pathlib
import subprocess
import sys
import xml.etree.ElementTree as ElementTree

import numpy as np
import pytest
from vtkmodules.util.numpy_support import vtk_to_numpy

import strainmorph
from strainmorph import morph, read_mesh, time_steps, write_series
from strainmorph.render import colour_scale


def read_pvd(path):
    root = ElementTree.parse(path).getroot()
    return [(float(d.get("timestep")), path.parent / d.get("file")) for d in root.iter("DataSet")]


def test_write_series_round_trip(data, tmp_path):
    alg = morph(read_mesh(data / "bar_source.vtu"), read_mesh(data / "bar_target.vtu"), frames=6)
    seen = []
    written = write_series(alg, tmp_path / "bar.pvd", progress=lambda k, n, t, f: seen.append((k, n, t)))
    assert [s[0] for s in seen] == list(range(6)) and all(s[1] == 6 for s in seen)
    entries = read_pvd(tmp_path / "bar.pvd")
    assert [t for t, _ in entries] == time_steps(alg)
    assert [p for _, p in entries] == written
    for t, path in entries:
        frame = read_mesh(path)
        alg.UpdateTimeStep(t)
        expected = vtk_to_numpy(alg.GetOutput().GetPoints().GetData())
        assert np.array_equal(vtk_to_numpy(frame.GetPoints().GetData()), expected)
        for name in ("epsilon_x", "epsilon_y", "gamma_xy"):
            assert np.array_equal(vtk_to_numpy(frame.GetCellData().GetArray(name)),
                                  vtk_to_numpy(alg.GetOutput().GetCellData().GetArray(name)))
        assert frame.GetPointData().GetArray("Displacement") is not None


def run_cli(*args):
    env = dict(os.environ)
    package_dir = pathlib.Path(strainmorph.__file__).resolve().parents[1]
    env["PYTHONPATH"] = os.pathsep.join([str(package_dir), env.get("PYTHONPATH", "")])
    return subprocess.run([sys.executable, "-m", "strainmorph", *map(str, args)],
                          capture_output=True, text=True, env=env, timeout=300)


def test_cli_morphs_the_bar(data, tmp_path):
    result = run_cli(data / "bar_source.vtu", data / "bar_target.vtu", "-o", tmp_path / "out" / "bar.pvd",
                     "--frames", "9")
    assert result.returncode == 0, result.stderr
    assert result.stdout.count("Newton iterations") == 9
    assert "residual W" in result.stdout
    entries = read_pvd(tmp_path / "out" / "bar.pvd")
    assert len(entries) == 9 and all(path.is_file() for _, path in entries)


def test_strain_curves_are_monotone_for_the_bar_and_not_for_linear_vertex(data):
    source, target = read_mesh(data / "bar_source.vtu"), read_mesh(data / "bar_target.vtu")
    cells = [0, 20, 40, 63]
    strain = strainmorph.strain_curves(morph(source, target, frames=11), cells)
    linear = strainmorph.strain_curves(morph(source, target, frames=11, method="linear-vertex"), cells)
    assert strain["time"].tolist() == [k / 10 for k in range(11)]
    assert strain["epsilon_x"].shape == (11, len(cells))
    for curves, monotone in ((strain, True), (linear, False)):
        steps = np.diff(curves["epsilon_x"], axis=0) * np.sign(curves["epsilon_x"][-1])
        assert (steps.min(axis=0) >= -1e-3 * np.abs(curves["epsilon_x"]).max()).all() == monotone


def test_cli_plot(data, tmp_path):
    result = run_cli(data / "bar_source.vtu", data / "bar_target.vtu", "-o", tmp_path / "bar.pvd",
                     "--frames", "7", "--plot", tmp_path / "curves.png", "--quiet")
    assert result.returncode == 0, result.stderr
    assert (tmp_path / "curves.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("array", ["gamma_xy", "strain_mismatch"])
def test_cli_png(data, tmp_path, array):
    result = run_cli(data / "bar_source.vtu", data / "bar_target.vtu", "-o", tmp_path / "bar.pvd",
                     "--frames", "4", "--png", tmp_path / "pictures", "--color-by", array, "--quiet")
    assert result.returncode == 0, result.stderr
    written = sorted(p.name for p in (tmp_path / "pictures").iterdir())
    assert written == ["contact_sheet.png"] + [f"frame_{k:04d}.png" for k in range(4)]
    for name in written:
        assert (tmp_path / "pictures" / name).read_bytes()[:4] == b"\x89PNG"


def test_cli_meshes_and_morphs_two_outlines(data, tmp_path):
    result = run_cli(data / "letter_O.vtp", data / "letter_D.vtp", "-o", tmp_path / "od.pvd", "--frames", "5")
    assert result.returncode == 0, result.stderr
    assert "meshed both outlines" in result.stdout
    entries = read_pvd(tmp_path / "od.pvd")
    assert len(entries) == 5
    first, last = read_mesh(entries[0][1]), read_mesh(entries[-1][1])
    assert first.GetNumberOfPoints() == last.GetNumberOfPoints() > 0


def test_cli_remeshes_two_meshes_that_differ_from_their_outlines(data, tmp_path):
    """The bar as triangles and the bent bar as quads: not one connectivity, so both are meshed
    again from their boundaries (said so), the frames ending on the two shapes' outlines."""
    result = run_cli(data / "bar_source.vtu", data / "bar_quad_target.vtu", "-o", tmp_path / "bar.pvd",
                     "--frames", "3")
    assert result.returncode == 0, result.stderr
    assert "the two meshes differ" in result.stdout and "meshed both outlines" in result.stdout
    entries = read_pvd(tmp_path / "bar.pvd")
    last = vtk_to_numpy(read_mesh(entries[-1][1]).GetPoints().GetData())[:, :2]
    corners = vtk_to_numpy(read_mesh(data / "bar_quad_target.vtu").GetPoints().GetData())[:, :2]
    bounds = lambda xy: (xy.min(axis=0).tolist(), xy.max(axis=0).tolist())
    assert bounds(last) == pytest.approx(bounds(corners), abs=1e-9)
    result = run_cli(data / "letter_O.vtp", data / "letter_D.vtp", "-o", tmp_path / "od.pvd", "--frames", "3")
    assert result.returncode == 0 and "differ" not in result.stdout, result.stdout


def test_cli_rejects_bad_input(data, tmp_path):
    out = tmp_path / "x.pvd"
    cases = [
        ((data / "missing.vtu", data / "bar_target.vtu", "-o", out), "no such file"),
        ((data / "make_bar.py", data / "bar_target.vtu", "-o", out), "unknown format"),
        ((data / "bar_source.vtu", data / "bar_quad_target.vtu", "-o", out, "--input", "meshes"),
         "identical connectivity"),
        ((data / "bar_source.vtu", data / "bar_target.vtu", "-o", out, "--frames", "1"),
         "NumberOfTimeSteps must be at least 2"),
        ((data / "bar_source.vtu", data / "bar_target.vtu", "-o", out, "--reference", "0", "0"),
         "same point"),
        ((data / "bar_source.vtu", data / "bar_target.vtu", "-o", tmp_path / "x.txt"), "must be a .pvd"),
        ((data / "bar_source.vtu", data / "bar_target.vtu", "-o", out, "--threads", "-1"),
         "--threads must be 0 (one per core) or more"),
    ]
    for args, expected in cases:
        result = run_cli(*args)
        assert result.returncode != 0, args
        assert expected in result.stderr, result.stderr
        assert "Traceback" not in result.stderr
    tetrahedron = tmp_path / "tetrahedron.vtk"  # flat, so that the cell type is what is wrong
    tetrahedron.write_text("# vtk DataFile Version 3.0\ntetrahedron\nASCII\nDATASET UNSTRUCTURED_GRID\n"
                           "POINTS 4 double\n0 0 0\n1 0 0\n0 1 0\n1 1 0\nCELLS 1 5\n4 0 1 2 3\n"
                           "CELL_TYPES 1\n10\n")
    outline_cases = [
        ((data / "letter_O.vtp", tetrahedron, "-o", out), "has a 3D cell (cell 0)"),
        ((data / "letter_O.vtp", data / "letter_D.vtp", "-o", out, "--clean", "-0.1"),
         "clean tolerance must be in [0, 1)"),
        ((data / "letter_O.vtp", data / "letter_D.vtp", "-o", out, "--edge-length", "-1"),
         "target edge length must be 0 (automatic) or positive"),
    ]
    for args, expected in outline_cases:
        result = run_cli(*args)
        assert result.returncode != 0 and expected in result.stderr, result.stderr
    garbage = tmp_path / "garbage.vtu"
    garbage.write_text("not xml at all")
    result = run_cli(garbage, data / "bar_target.vtu", "-o", out)
    assert result.returncode != 0 and "cannot read" in result.stderr and "Traceback" not in result.stderr


def test_cli_morphs_csv_outline_into_svg_outline(tmp_path):
    square = tmp_path / "square.csv"
    square.write_text("x,y\n0,0\n3,0\n3,3\n0,3\n\n1,1\n1,2\n2,2\n2,1\n")
    ring = tmp_path / "ring.svg"
    ring.write_text("<svg xmlns='http://www.w3.org/2000/svg'><path d='M 0 0 A 2 2 0 1 0 4 0 A 2 2 0 1 0 0 0 Z "
                    "M 1 0 A 1 1 0 1 0 3 0 A 1 1 0 1 0 1 0 Z'/></svg>")
    result = run_cli(square, ring, "-o", tmp_path / "out.pvd", "--frames", "4")
    assert result.returncode == 0, result.stderr
    entries = read_pvd(tmp_path / "out.pvd")
    assert len(entries) == 4
    assert read_mesh(entries[-1][1]).GetNumberOfPoints() > 0


def test_cli_names_the_line_of_a_malformed_csv_and_a_broken_svg(data, tmp_path):
    bad_csv = tmp_path / "bad.csv"
    bad_csv.write_text("0,0\n1,0\n1,one\n")
    broken_svg = tmp_path / "broken.svg"
    broken_svg.write_text("<svg><path d='M 0 0 L 1")
    for path, expected in ((bad_csv, "bad.csv:3: expected numbers"), (broken_svg, "not an SVG file")):
        result = run_cli(path, data / "letter_D.vtp", "-o", tmp_path / "x.pvd")
        assert result.returncode == 1, result.stderr
        assert expected in result.stderr and "Traceback" not in result.stderr
        assert len(result.stderr.strip().splitlines()) == 1


def test_frame_blocks_cover_every_step_once_in_order():
    from strainmorph.parallel import frame_blocks

    for count in (1, 2, 7, 31, 301):
        for parts in (1, 2, 3, 8):
            blocks = frame_blocks(count, parts)
            assert len(blocks) == parts
            assert [k for block in blocks for k in block] == list(range(count))
            sizes = [len(block) for block in blocks]
            assert max(sizes) - min(sizes) <= 1


def test_parallel_writer_without_mpi_is_the_serial_writer(data, tmp_path):
    from strainmorph.parallel import write_series_parallel

    source, target = read_mesh(data / "bar_source.vtu"), read_mesh(data / "bar_target.vtu")
    written = write_series_parallel(morph(source, target, frames=5), tmp_path / "p" / "bar.pvd")
    serial = write_series(morph(source, target, frames=5), tmp_path / "s" / "bar.pvd")
    assert [p.name for p in written] == [p.name for p in serial]
    assert (tmp_path / "p" / "bar.pvd").read_text() == (tmp_path / "s" / "bar.pvd").read_text()
    for a, b in zip(written, serial):
        assert np.array_equal(vtk_to_numpy(read_mesh(a).GetPoints().GetData()),
                              vtk_to_numpy(read_mesh(b).GetPoints().GetData()))


def test_cli_draws_progress_bars_on_a_terminal(data, tmp_path):
    import pty

    env = dict(os.environ)
    package_dir = pathlib.Path(strainmorph.__file__).resolve().parents[1]
    env["PYTHONPATH"] = os.pathsep.join([str(package_dir), env.get("PYTHONPATH", "")])
    controller, terminal = pty.openpty()
    process = subprocess.Popen([sys.executable, "-m", "strainmorph", data / "letter_O.vtp", data / "letter_D.vtp",
                                "-o", tmp_path / "od.pvd", "--frames", "5", "--threads", "2"],
                               stdout=terminal, stderr=subprocess.PIPE, env=env)
    os.close(terminal)
    output = b""
    while True:
        try:
            chunk = os.read(controller, 4096)
        except OSError:  # the terminal is closed once the command is done
            break
        if not chunk:
            break
        output += chunk
    assert process.wait(timeout=300) == 0, process.stderr.read()
    os.close(controller)
    text = output.decode()
    last_morph_line = [line for line in text.split("\r") if line.startswith("morph [")][-1]
    assert "] 5/5" in last_morph_line and "#" * 30 in last_morph_line
    assert any(line.startswith("mesh  [") for line in text.split("\r"))
    assert "Newton iterations" not in text  # the per-frame lines are for pipes and logs


def test_cli_passes_on_the_meshing_warning_over_the_point_budget(tmp_path):
    """The command line silences VTK's output window, so the meshing's warnings come through
    isomorphic_meshes: Serif a -> Sans M needs more points than its budget (636 for 288)."""
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    paths = []
    for name, (text, family) in (("a", ("a", "DejaVu Serif")), ("m", ("M", "DejaVu Sans"))):
        writer = vtkXMLPolyDataWriter()
        writer.SetFileName(str(tmp_path / f"{name}.vtp"))
        writer.SetInputData(strainmorph.glyph_polydata(text, family))
        writer.Write()
        paths.append(tmp_path / f"{name}.vtp")
    result = run_cli(*paths, "-o", tmp_path / "am.pvd", "--frames", "2")
    assert result.returncode == 0, result.stderr
    assert "strainmorph: warning: the meshes have" in result.stderr
    assert "more than the automatic density's target of 288" in result.stderr


def test_picture_colour_scales_centre_each_array():
    frames = [(None, np.array([-0.2, 0.1])), (None, np.array([0.05, 0.3]))]
    assert colour_scale("epsilon_x", frames) == ("coolwarm", -0.3, 0.3)
    ratios = [(None, np.array([0.5, 1.2]))]
    assert colour_scale("area_ratio", ratios) == ("coolwarm", 0.5, 1.5)
    mismatch = [(None, np.array([0.0, 0.02])), (None, np.array([0.04]))]
    assert colour_scale("strain_mismatch", mismatch) == ("viridis", 0.0, 0.04)


def test_pictures_of_a_morph_in_a_plane_of_constant_y(data):
    """Frames in the plane y = const are drawn in that plane's axes (z, x): the same polygons as
    the morph of the same mesh in the plane z = 0."""
    from vtkmodules.util.numpy_support import numpy_to_vtk
    from vtkmodules.vtkCommonDataModel import vtkUnstructuredGrid

    from strainmorph.render import _frame_polygons

    def in_xz(mesh):
        copy = vtkUnstructuredGrid()
        copy.DeepCopy(mesh)
        xy = vtk_to_numpy(mesh.GetPoints().GetData())[:, :2].astype(float)
        copy.GetPoints().SetData(numpy_to_vtk(np.column_stack([xy[:, 1], np.full(len(xy), 2.0), xy[:, 0]]), deep=1))
        return copy

    source, target = read_mesh(data / "bar_source.vtu"), read_mesh(data / "bar_target.vtu")
    flat, _ = _frame_polygons(morph(source, target, frames=3), 0.5, "epsilon_x")
    turned, _ = _frame_polygons(morph(in_xz(source), in_xz(target), frames=3), 0.5, "epsilon_x")
    assert all(np.array_equal(a, b) for a, b in zip(flat, turned))
