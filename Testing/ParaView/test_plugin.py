"""The ParaView plugin from pvpython/pvbatch: letter outlines -> isomorphic meshes -> morph.

Usage: pvpython test_plugin.py PLUGIN DATA_DIR OUTPUT_DIR. Exits non-zero on the first failure.
"""
import os
import sys
import xml.etree.ElementTree as ElementTree

from paraview import servermanager
from paraview.simple import (
    Disk,
    ExtractSelection,
    IDSelectionSource,
    LoadPlugin,
    OutputPort,
    PlotDataOverTime,
    PolyLineSource,
    SaveData,
    XMLPolyDataReader,
    XMLUnstructuredGridReader,
)

plugin, data, output = sys.argv[1:4]
LoadPlugin(plugin, remote=False, ns=globals())

source = XMLPolyDataReader(FileName=[os.path.join(data, "letter_O.vtp")])
target = XMLPolyDataReader(FileName=[os.path.join(data, "letter_D.vtp")])
meshes = IsomorphicMeshes(Source=source, Target=target)  # noqa: F821 (from the plugin)
morph = StrainInterpolationMorph(Source=OutputPort(meshes, 0), Target=OutputPort(meshes, 1))  # noqa: F821
morph.NumberOfTimeSteps = 6

source_mesh = servermanager.Fetch(meshes, arg1=None, arg2=None, idx=0)
target_mesh = servermanager.Fetch(meshes, arg1=None, arg2=None, idx=1)
assert source_mesh.GetNumberOfPoints() == target_mesh.GetNumberOfPoints() > 0
assert source_mesh.GetNumberOfCells() == target_mesh.GetNumberOfCells() > 0
assert source_mesh.GetCellData().GetArray("PatchId") is not None

morph.UpdatePipelineInformation()
times = list(morph.TimestepValues)
assert times == [k / 5 for k in range(6)], times
sequential_points = []
for t in times:
    # The proxy's UpdatePipeline(t): paraview.simple treats time 0.0 as "no time".
    morph.UpdatePipeline(t)
    frame = servermanager.Fetch(morph)
    assert frame.GetNumberOfPoints() == source_mesh.GetNumberOfPoints()
    sequential_points.append([frame.GetPoint(p) for p in range(frame.GetNumberOfPoints())])
    for name in ("epsilon_x", "epsilon_y", "gamma_xy"):
        assert frame.GetCellData().GetArray(name) is not None, name
    assert frame.GetPointData().GetArray("Displacement") is not None

# Two threads, in blocks of time steps: the same frames to the Newton tolerance.
threaded = StrainInterpolationMorph(Source=OutputPort(meshes, 0), Target=OutputPort(meshes, 1))  # noqa: F821
threaded.NumberOfTimeSteps = 6
threaded.NumberOfThreads = 2
bounds = source_mesh.GetBounds()
diagonal = ((bounds[1] - bounds[0]) ** 2 + (bounds[3] - bounds[2]) ** 2) ** 0.5
for t, expected in zip(times, sequential_points):
    threaded.UpdatePipeline(t)
    frame = servermanager.Fetch(threaded)
    worst = max(abs(a - b) for p, q in zip(expected, (frame.GetPoint(i) for i in range(len(expected))))
                for a, b in zip(p, q))
    assert worst <= 1e-5 * diagonal, (t, worst)

# Strain-versus-time curves of selected cells (the paper's Figure 3 inside ParaView).
morph.UpdatePipeline(1.0)
last_frame = servermanager.Fetch(morph)
cells = [3, 40]
selection = IDSelectionSource(IDs=[0, cells[0], 0, cells[1]], FieldType="CELL")
picked = ExtractSelection(Input=morph, Selection=selection)
curves = PlotDataOverTime(Input=picked, FieldAssociation="Cells", OnlyReportSelectionStatistics=0)
curves.UpdatePipeline()
tables = servermanager.Fetch(curves)
assert tables.GetNumberOfBlocks() == len(cells)
for block, cell in enumerate(cells):
    table = tables.GetBlock(block)
    assert table.GetNumberOfRows() == len(times)
    for name in ("epsilon_x", "epsilon_y", "gamma_xy"):
        column = table.GetColumnByName(name)
        assert column is not None, name
        assert abs(column.GetValue(0)) < 1e-12  # the source is unstrained
        expected = last_frame.GetCellData().GetArray(name).GetValue(cell)
        assert abs(column.GetValue(len(times) - 1) - expected) < 1e-12, (name, cell)

series = os.path.join(output, "plugin_series.pvd")
SaveData(series, proxy=morph, WriteTimeSteps=1)
entries = [d for d in ElementTree.parse(series).getroot().iter("DataSet")]
assert [float(d.get("timestep")) for d in entries] == times, [d.get("timestep") for d in entries]
# ParaView's own sources as shapes: Disk, a quad mesh of an annulus (its boundary is the
# outline: the outer rim and the hole), against a closed Poly Line (a square, whose hole opens
# from a slit).
annulus = Disk(InnerRadius=0.4, OuterRadius=1.0, RadialResolution=3, CircumferentialResolution=32)
square = PolyLineSource(Points=[-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0], Closed=1)
source_meshes = IsomorphicMeshes(Source=annulus, Target=square)  # noqa: F821
annulus_mesh = servermanager.Fetch(source_meshes, arg1=None, arg2=None, idx=0)
square_mesh = servermanager.Fetch(source_meshes, arg1=None, arg2=None, idx=1)
assert annulus_mesh.GetNumberOfPoints() == square_mesh.GetNumberOfPoints() > 0
assert annulus_mesh.GetFieldData().GetArray("InputBoundaryPoints").GetValue(0) == 64
assert annulus_mesh.GetFieldData().GetArray("MinimumAngle").GetValue(0) > 0.0
rims = 0
for p in range(annulus_mesh.GetNumberOfPoints()):
    x, y, _ = annulus_mesh.GetPoint(p)
    rims += min(abs((x * x + y * y) ** 0.5 - r) for r in (0.4, 1.0)) < 1e-6
assert rims >= 64, rims
# An unstructured grid (the bar's triangles) is a shape too, by its boundary.
bar = XMLUnstructuredGridReader(FileName=[os.path.join(data, "bar_source.vtu")])
bar_meshes = IsomorphicMeshes(Source=bar, Target=annulus)  # noqa: F821
bar_mesh = servermanager.Fetch(bar_meshes, arg1=None, arg2=None, idx=0)
bar_input = servermanager.Fetch(bar)
assert bar_mesh.GetNumberOfPoints() > 0
assert bar_mesh.GetBounds() == bar_input.GetBounds(), (bar_mesh.GetBounds(), bar_input.GetBounds())

print(f"plugin test passed: {len(times)} frames, {frame.GetNumberOfPoints()} points")
