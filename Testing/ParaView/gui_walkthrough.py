"""Run inside the ParaView GUI (paraview --dr --script=...): the README walk-through.

Loads the plugin, meshes the O and D outlines, morphs them, shows the mid frame coloured by
epsilon_x beside the strain-versus-time curves of two cells (PlotDataOverTime), saves the
layout as an image and what it saw as JSON, then quits. The paths come from the environment:
STRAINMORPH_PLUGIN, STRAINMORPH_DATA, STRAINMORPH_OUTPUT (a directory).
"""
import json
import os
import traceback

from paraview import servermanager
from paraview.simple import (
    AssignViewToLayout,
    ColorBy,
    CreateView,
    ExtractSelection,
    GetActiveViewOrCreate,
    GetAnimationScene,
    GetLayout,
    GetScalarBar,
    GetTimeKeeper,
    IDSelectionSource,
    LoadPlugin,
    OutputPort,
    PlotDataOverTime,
    Render,
    ResetCamera,
    SaveScreenshot,
    SetActiveView,
    Show,
    XMLPolyDataReader,
)

output = os.environ["STRAINMORPH_OUTPUT"]
report = {"ok": False}
try:
    LoadPlugin(os.environ["STRAINMORPH_PLUGIN"], remote=False, ns=globals())
    data = os.environ["STRAINMORPH_DATA"]
    source = XMLPolyDataReader(registrationName="letter_O.vtp", FileName=[os.path.join(data, "letter_O.vtp")])
    target = XMLPolyDataReader(registrationName="letter_D.vtp", FileName=[os.path.join(data, "letter_D.vtp")])
    meshes = IsomorphicMeshes(Source=source, Target=target)  # noqa: F821 (from the plugin)
    morph = StrainInterpolationMorph(  # noqa: F821
        Source=OutputPort(meshes, 0), Target=OutputPort(meshes, 1), NumberOfTimeSteps=11)

    view = GetActiveViewOrCreate("RenderView")
    display = Show(morph, view)
    display.SetRepresentationType("Surface With Edges")
    ColorBy(display, ("CELLS", "epsilon_x"))
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    scene.AnimationTime = 0.5
    lookup = display.LookupTable
    lookup.RescaleTransferFunction(-0.3, 0.3)  # one fixed range, as for a whole sequence
    display.SetScalarBarVisibility(view, True)
    scalar_bar = GetScalarBar(lookup, view)
    scalar_bar.Orientation = "Horizontal"
    scalar_bar.WindowLocation = "Lower Center"
    view.OrientationAxesVisibility = 0
    view.InteractionMode = "2D"
    ResetCamera(view)
    view.CameraParallelScale *= 1.3

    cells = [3, 40]
    selection = IDSelectionSource(IDs=[0, cells[0], 0, cells[1]], FieldType="CELL")
    picked = ExtractSelection(Input=morph, Selection=selection)
    curves = PlotDataOverTime(Input=picked, FieldAssociation="Cells", OnlyReportSelectionStatistics=0)
    layout = GetLayout(view)
    layout.SplitHorizontal(0, 0.55)
    chart = CreateView("XYChartView")
    AssignViewToLayout(view=chart, layout=layout, hint=2)
    chart_display = Show(curves, chart)
    chart_display.CompositeDataSetIndex = [1 + k for k in range(len(cells))]  # every cell's block
    chart.LeftAxisTitle = "strain"
    chart.BottomAxisTitle = "t"
    chart.LegendLocation = "TopLeft"
    # PlotDataOverTime names each cell's block by its id in the morph.
    visible = [f"{name} (originalId={cell})" for cell in cells for name in ("epsilon_x", "epsilon_y")]
    chart_display.SeriesVisibility = visible
    colors = ["0.85", "0.1", "0.1", "0.95", "0.55", "0.55", "0.1", "0.3", "0.8", "0.55", "0.65", "0.95"]
    chart_display.SeriesColor = [v for name, k in zip(visible, range(4)) for v in [name, *colors[3 * k:3 * k + 3]]]
    tables = servermanager.Fetch(curves)
    values = [tables.GetBlock(b).GetColumnByName(name.split()[0]).GetRange()
              for b in range(tables.GetNumberOfBlocks()) for name in visible[:2]]
    low, high = min(v[0] for v in values), max(v[1] for v in values)
    margin = 0.05 * (high - low)
    chart.LeftAxisUseCustomRange = 1
    chart.LeftAxisRangeMinimum, chart.LeftAxisRangeMaximum = low - margin, high + margin
    SetActiveView(view)
    Render(view)
    Render(chart)
    SaveScreenshot(os.path.join(output, "gui_walkthrough.png"), layout, ImageResolution=[1200, 500])

    frame = servermanager.Fetch(morph)
    report.update(
        ok=True,
        timesteps=list(GetTimeKeeper().TimestepValues),
        animation_time=scene.AnimationTime,
        points=frame.GetNumberOfPoints(),
        cell_arrays=[frame.GetCellData().GetArrayName(i) for i in range(frame.GetCellData().GetNumberOfArrays())],
        chart_series=visible,
    )
except Exception:  # the GUI would stay open on an error: report it and quit instead
    report["error"] = traceback.format_exc()
with open(os.path.join(output, "gui_walkthrough.json"), "w") as stream:
    json.dump(report, stream)
os._exit(0 if report["ok"] else 1)
