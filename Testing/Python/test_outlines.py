"""CSV and SVG outlines: exact geometry of what is read, errors with places, and a morph from them."""
import math

import numpy as np
import pytest
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkOutputWindow

from strainmorph import (MorphError, isomorphic_meshes, morph, read_mesh, vtkStrainInterpolationMorph,
                         write_series)
from strainmorph.outlines import (OutlineError, glyph_polydata, outline_polydata, read_csv_outline,
                                  read_svg_outline, with_inner_anchors)


def loops_of(shape):
    """The loops of outline polydata as (n, 2) arrays, and their anchor ids."""
    xy = vtk_to_numpy(shape.GetPoints().GetData())[:, :2]
    anchors = vtk_to_numpy(shape.GetPointData().GetArray("AnchorId"))
    loops = []
    for c in range(shape.GetNumberOfCells()):
        ids = [shape.GetCell(c).GetPointId(k) for k in range(shape.GetCell(c).GetNumberOfPoints())]
        loops.append((xy[ids], anchors[ids]))
    return loops


def signed_area(xy):
    x, y = xy[:, 0], xy[:, 1]
    return 0.5 * float(np.sum(x * np.roll(y, -1) - np.roll(x, -1) * y))


def test_csv_blank_rows_separate_loops_and_anchor_column_is_read(tmp_path):
    path = tmp_path / "square.csv"
    path.write_text("# square with a hole\nx,y,anchor\n0,0,0\n4,0,1\n4,4,\n0,4\n0,0\n\n1;1\n1 3\n3\t3\n3,1\n")
    loops = loops_of(read_csv_outline(path))
    assert len(loops) == 2
    outer, hole = loops
    assert np.array_equal(outer[0], [[0, 0], [4, 0], [4, 4], [0, 4]])  # closing point dropped
    assert list(outer[1]) == [0, 1, -1, -1]
    assert np.array_equal(hole[0], [[1, 1], [1, 3], [3, 3], [3, 1]])
    assert list(hole[1]) == [-1] * 4


def test_csv_loop_column_groups_rows_in_any_order(tmp_path):
    path = tmp_path / "loops.csv"
    path.write_text("loop,x,y\nouter,0,0\nhole,1,1\nouter,2,0\nhole,1,1.5\nouter,2,2\nhole,1.5,1.5\n")
    loops = loops_of(read_csv_outline(path))
    assert [len(xy) for xy, _ in loops] == [3, 3]
    assert np.array_equal(loops[0][0], [[0, 0], [2, 0], [2, 2]])


@pytest.mark.parametrize("suffix, text, message", [
    (".csv", "0,0\n1,zero\n1,1\n", ":2: expected numbers"),
    (".csv", "0,0\n1,0\n0,0\n", "fewer than 3 distinct points"),
    (".csv", "a,b\n0,0\n", "header must name columns x and y"),
    (".csv", "# nothing\n", "no points found"),
    (".csv", "0,0\n1,0\nnan,1\n", "non-finite"),
    (".svg", "<svg xmlns='http://www.w3.org/2000/svg'><path d='M0 0 L1 0 X 1 1'/></svg>", "unknown path command"),
    (".svg", "<svg xmlns='http://www.w3.org/2000/svg'><circle r='3'/>", "not an SVG file"),
    (".svg", "<html/>", "root element <html>"),
    (".svg", "<svg xmlns='http://www.w3.org/2000/svg'><text>A</text></svg>", "no path, polygon"),
    (".svg", "<svg xmlns='http://www.w3.org/2000/svg'><path d='10 10 L 3'/></svg>", "starts with a number"),
    (".svg", "<svg xmlns='http://www.w3.org/2000/svg'><path d='M0 0 C 1 2'/></svg>", "needs 6 numbers"),
])
def test_outline_errors_name_the_problem(tmp_path, suffix, text, message):
    path = tmp_path / f"bad{suffix}"
    path.write_text(text)
    reader = {".csv": read_csv_outline, ".svg": read_svg_outline}[suffix]
    with pytest.raises(OutlineError, match=message):
        reader(path)
    with pytest.raises(MorphError, match=message):
        read_mesh(path)


def test_refused_inputs_raise_their_messages_and_print_nothing(data, tmp_path):
    # The filter's error is the exception's text; the pipeline's report that the filter failed
    # (a dump of the request) is not printed after it, and the pipeline's own errors become the
    # text where the filter has none. (The tests' output window, conftest.py, keeps what would
    # be printed.)
    window = vtkOutputWindow.GetInstance()
    printed_before = window.GetOutput()
    pentagram = np.array([[math.cos(0.8 * math.pi * k), math.sin(0.8 * math.pi * k)] for k in range(5)])
    square = np.array([[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]])
    with pytest.raises(MorphError, match="boundary intersects itself"):
        isomorphic_meshes(outline_polydata([pentagram]), outline_polydata([square]))
    alg = vtkStrainInterpolationMorph()
    alg.SetInputData(0, read_mesh(data / "bar_source.vtu"))  # no target on port 1
    with pytest.raises(MorphError, match="Input port 1 .* has 0 connections"):
        write_series(alg, tmp_path / "series.pvd")
    assert window.GetOutput() == printed_before


def test_svg_transforms_are_applied_and_y_is_flipped(tmp_path):
    path = tmp_path / "shapes.svg"
    path.write_text("""<svg xmlns="http://www.w3.org/2000/svg">
      <g transform="translate(10,20) scale(2)">
        <rect x="1" y="2" width="3" height="4"/>
      </g>
      <polygon points="0,0 10,0 0,10" transform="rotate(90)"/>
    </svg>""")
    (rect, _), (triangle, _) = loops_of(read_svg_outline(path))
    # rect corners (1,2)..(4,6) -> (2,4)..(8,12) scaled, (12,24)..(18,32) moved, then y negated
    assert np.allclose(rect, [[12, -24], [18, -24], [18, -32], [12, -32]])
    assert np.allclose(triangle, [[0, 0], [0, -10], [-10, 0]], atol=1e-12)
    # the flip turns SVG's clockwise-on-screen rectangle into a clockwise loop in y-up axes
    assert signed_area(rect) == pytest.approx(-2 * 3 * 2 * 4)


@pytest.mark.parametrize("samples", [4, 16, 64])
def test_svg_arcs_and_curves_converge_to_the_exact_areas(tmp_path, samples):
    radius = 5.0
    path = tmp_path / "curves.svg"
    # a circle as two relative arcs, and a quadratic-capped square: area 40*40 + (2/3)*40*10
    path.write_text(f"""<svg xmlns="http://www.w3.org/2000/svg"><path d="
      M 100 0 a {radius} {radius} 0 1 0 {2 * radius} 0 a {radius} {radius} 0 1 0 {-2 * radius} 0 z
      M0 0 H40 V40 Q20 60 0 40 Z"/></svg>""")
    (circle, _), (capped, _) = loops_of(read_svg_outline(path, samples_per_curve=samples))
    exact_circle = math.pi * radius ** 2
    polygon_circle = 0.5 * len(circle) * radius ** 2 * math.sin(2 * math.pi / len(circle))
    assert abs(signed_area(circle)) == pytest.approx(polygon_circle, rel=1e-9)  # points on the circle
    assert np.allclose(np.hypot(circle[:, 0] - 105, circle[:, 1]), radius)
    assert abs(abs(signed_area(circle)) - exact_circle) < 2 * math.pi ** 3 * radius ** 2 / len(circle) ** 2
    exact_capped = 1600 + (2 / 3) * 40 * 10  # the quadratic's apex is at 50 = 40 + 10
    assert abs(abs(signed_area(capped)) - exact_capped) <= 40 * 10 * 2.0 / samples ** 2


def test_svg_arc_flags_without_separators_read_as_with_them(tmp_path):
    spaced, compact = tmp_path / "spaced.svg", tmp_path / "compact.svg"
    spaced.write_text("<svg xmlns='http://www.w3.org/2000/svg'><path d='M0 0a5 5 0 1 0 10 0 a5 5 0 1 0 -10 0z'/></svg>")
    compact.write_text("<svg xmlns='http://www.w3.org/2000/svg'><path d='M0,0a5,5,0,1010,0a5 5 0 10-10 0z'/></svg>")
    (a, _), = loops_of(read_svg_outline(spaced))
    (b, _), = loops_of(read_svg_outline(compact))
    assert np.array_equal(a, b)
    assert np.allclose(np.hypot(a[:, 0] - 5, a[:, 1]), 5)


def test_csv_square_morphs_into_svg_disk(tmp_path):
    square = tmp_path / "square.csv"
    square.write_text("\n".join(f"{x},{y}" for x, y in [(0, 0), (2, 0), (2, 2), (0, 2)]))
    disk = tmp_path / "disk.svg"
    disk.write_text("<svg xmlns='http://www.w3.org/2000/svg'><circle cx='1' cy='1' r='1.2'/></svg>")
    source, target = isomorphic_meshes(read_mesh(square), read_mesh(disk))
    assert source.GetNumberOfPoints() == target.GetNumberOfPoints()
    alg = morph(source, target, frames=5)
    written = write_series(alg, tmp_path / "out" / "morph.pvd")
    assert len(written) == 5
    last = vtk_to_numpy(read_mesh(written[-1]).GetPoints().GetData())[:, :2]
    assert np.allclose(last, vtk_to_numpy(target.GetPoints().GetData())[:, :2], atol=1e-9)


def test_outline_inner_anchors_become_one_vertex_of_both_meshes():
    square = [(0, 0), (4, 0), (4, 4), (0, 4)]
    disk = [(2 + 2 * math.cos(a), 2 + 2 * math.sin(a)) for a in np.linspace(0, 2 * math.pi, 32, endpoint=False)]
    source = outline_polydata([square], inner_anchors={7: (1.1, 2.9)})
    target = outline_polydata([disk], inner_anchors={7: (2.7, 1.3)})
    source_mesh, target_mesh = isomorphic_meshes(source, target)
    ids = list(vtk_to_numpy(source_mesh.GetPointData().GetArray("AnchorId")))
    v = ids.index(7)
    assert tuple(vtk_to_numpy(source_mesh.GetPoints().GetData())[v, :2]) == (1.1, 2.9)
    assert tuple(vtk_to_numpy(target_mesh.GetPoints().GetData())[v, :2]) == (2.7, 1.3)
    with pytest.raises(OutlineError, match="inner anchor -1 needs an id >= 0"):
        outline_polydata([square], inner_anchors={-1: (1.0, 1.0)})


def test_csv_inner_rows_are_inner_anchors(tmp_path):
    square = tmp_path / "square.csv"
    square.write_text("x,y,anchor,loop\n0,0,-1,a\n4,0,-1,a\n4,4,-1,a\n0,4,-1,a\n1.5,2.5,3,inner\n")
    disk = tmp_path / "disk.csv"
    rows = [f"{2 + 2 * math.cos(a)},{2 + 2 * math.sin(a)},-1,a" for a in np.linspace(0, 2 * math.pi, 24, endpoint=False)]
    disk.write_text("x,y,anchor,loop\n" + "\n".join(rows) + "\n2.5,1.5,3,inner\n")
    source, target = read_csv_outline(square), read_csv_outline(disk)
    assert source.GetNumberOfVerts() == 1 and source.GetNumberOfPolys() == 1
    source_mesh, target_mesh = isomorphic_meshes(source, target)
    v = list(vtk_to_numpy(source_mesh.GetPointData().GetArray("AnchorId"))).index(3)
    assert tuple(vtk_to_numpy(source_mesh.GetPoints().GetData())[v, :2]) == (1.5, 2.5)
    assert tuple(vtk_to_numpy(target_mesh.GetPoints().GetData())[v, :2]) == (2.5, 1.5)
    bad = tmp_path / "bad.csv"
    bad.write_text("x,y,anchor,loop\n0,0,-1,a\n4,0,-1,a\n4,4,-1,a\n1,1,-1,inner\n")
    with pytest.raises(OutlineError, match="bad.csv:5: an inner anchor needs its own anchor id"):
        read_csv_outline(bad)


@pytest.mark.parametrize("letter", "ABCDOPSZ")
def test_glyph_outlines_are_the_sample_letters(data, letter):
    """glyph_polydata in DejaVu Sans gives back each committed sample letter, the same points
    in the same loops (Data/make_letters.py made them the same way; the Bezier evaluation
    differs from its own in the last bit, hence the tolerance)."""
    def polygons(shape):
        xy = vtk_to_numpy(shape.GetPoints().GetData())[:, :2]
        cells = range(shape.GetNumberOfCells())
        return [xy[[shape.GetCell(c).GetPointId(k) for k in range(shape.GetCell(c).GetNumberOfPoints())]]
                for c in cells]

    made = polygons(glyph_polydata(letter))
    sample = polygons(read_mesh(data / f"letter_{letter}.vtp"))
    assert len(made) == len(sample)
    for ours, theirs in zip(made, sample):
        assert ours.shape == theirs.shape
        assert np.abs(ours - theirs).max() < 1e-12


def test_glyph_without_contour_is_an_error():
    with pytest.raises(OutlineError, match="no closed contour"):
        glyph_polydata(" ")


def test_inner_anchors_are_added_and_the_shape_keeps_its_own():
    square = [(0, 0), (2, 0), (2, 2), (0, 2)]
    shape = outline_polydata([square], anchors=[[3, -1, 4, -1]], inner_anchors={9: (1.0, 0.5)})
    anchored = with_inner_anchors(shape, [(0.5, 1.5), (1.5, 1.5)], 20)
    assert shape.GetNumberOfPoints() == 5  # the input is left as it was
    ids = list(vtk_to_numpy(anchored.GetPointData().GetArray("AnchorId")))
    assert ids == [3, -1, 4, -1, 9, 20, 21]
    assert anchored.GetVerts().GetNumberOfCells() == 3
    xy = vtk_to_numpy(anchored.GetPoints().GetData())[:, :2]
    assert np.array_equal(xy[5:], [[0.5, 1.5], [1.5, 1.5]])
    # A shape without AnchorId gets -1 for its own points.
    bare = outline_polydata([square])
    bare.GetPointData().RemoveArray("AnchorId")
    assert list(vtk_to_numpy(with_inner_anchors(bare, [(1, 1)], 0).GetPointData().GetArray("AnchorId"))) == [-1] * 4 + [0]
    with pytest.raises(OutlineError, match="ids must be >= 0"):
        with_inner_anchors(shape, [(1, 1)], -1)
    with pytest.raises(OutlineError, match="finite"):
        with_inner_anchors(shape, [(math.nan, 1)], 30)
