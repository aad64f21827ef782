"""The ParaView plugin from pvpython/pvbatch: letter outlines -> isomorphic meshes -> morph.

Usage: pvpython test_plugin.py PLUGIN DATA_DIR OUTPUT_DIR. Exits non-zero on the first failure.
"""
import os
import sys
import xml.etree.ElementTree as ElementTree

from paraview import servermanager
from paraview.simple import (
    LoadPlugin,
    OutputPort,
    SaveData,
    UpdatePipeline,
    XMLPolyDataReader,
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
for t in times:
    # The proxy's UpdatePipeline(t): paraview.simple treats time 0.0 as "no time".
    morph.UpdatePipeline(t)
    frame = servermanager.Fetch(morph)
    assert frame.GetNumberOfPoints() == source_mesh.GetNumberOfPoints()
    for name in ("epsilon_x", "epsilon_y", "gamma_xy"):
        assert frame.GetCellData().GetArray(name) is not None, name
    assert frame.GetPointData().GetArray("Displacement") is not None

series = os.path.join(output, "plugin_series.pvd")
SaveData(series, proxy=morph, WriteTimeSteps=1)
entries = [d for d in ElementTree.parse(series).getroot().iter("DataSet")]
assert [float(d.get("timestep")) for d in entries] == times, [d.get("timestep") for d in entries]
print(f"plugin test passed: {len(times)} frames, {frame.GetNumberOfPoints()} points")
