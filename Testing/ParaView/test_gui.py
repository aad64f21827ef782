"""The ParaView GUI under Xvfb: the plugin loads, both filters apply, the picture matches the baseline.

Runs `paraview --dr --script=gui_walkthrough.py` inside `xvfb-run` (this ParaView renders only
with an X server). Set STRAINMORPH_UPDATE_BASELINE=1 to store the new picture as the baseline
after a deliberate change of the rendering.
"""
import json
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkIOImage import vtkPNGReader

HERE = pathlib.Path(__file__).resolve().parent
BASELINE = HERE.parent / "Baseline" / "gui_walkthrough.png"
#: A pixel differs when a channel is off by more than this (anti-aliasing, font hinting).
CHANNEL_TOLERANCE = 32
#: The share of differing pixels a match allows.
PIXEL_FRACTION_TOLERANCE = 0.005


def read_png(path):
    reader = vtkPNGReader()
    reader.SetFileName(str(path))
    reader.Update()
    image = reader.GetOutput()
    width, height, _ = image.GetDimensions()
    pixels = vtk_to_numpy(image.GetPointData().GetScalars())
    return pixels.reshape(height, width, -1)[:, :, :3].astype(int)


def differing_fraction(image, baseline):
    """Share of pixels with a channel off by more than CHANNEL_TOLERANCE (1 when sizes differ)."""
    if image.shape != baseline.shape:
        return 1.0
    return float(np.mean(np.abs(image - baseline).max(axis=2) > CHANNEL_TOLERANCE))


@pytest.fixture(scope="module")
def walkthrough(tmp_path_factory):
    output = tmp_path_factory.mktemp("gui")
    env = dict(os.environ,
               STRAINMORPH_PLUGIN=os.environ["STRAINMORPH_PLUGIN"],
               STRAINMORPH_DATA=str(HERE.parents[1] / "Data"),
               STRAINMORPH_OUTPUT=str(output))
    result = subprocess.run(
        ["xvfb-run", "-a", "-s", "-screen 0 1600x1200x24", "paraview", "--dr",
         f"--script={HERE / 'gui_walkthrough.py'}"],
        capture_output=True, text=True, env=env, timeout=240)
    report_path = output / "gui_walkthrough.json"
    assert report_path.is_file(), f"the GUI script did not finish (exit {result.returncode}): {result.stderr[-2000:]}"
    report = json.loads(report_path.read_text())
    assert report["ok"], report.get("error")
    return report, output / "gui_walkthrough.png"


def test_gui_applies_both_filters_and_animates_the_frames(walkthrough):
    report, _ = walkthrough
    assert report["timesteps"] == pytest.approx([k / 10 for k in range(11)])
    assert report["animation_time"] == pytest.approx(0.5)
    assert report["points"] > 0
    assert {"epsilon_x", "epsilon_y", "gamma_xy", "PatchId"} <= set(report["cell_arrays"])
    assert len(report["chart_series"]) == 4


def test_gui_screenshot_matches_the_baseline(walkthrough):
    _, picture = walkthrough
    if os.environ.get("STRAINMORPH_UPDATE_BASELINE") == "1":
        shutil.copyfile(picture, BASELINE)
    image, baseline = read_png(picture), read_png(BASELINE)
    fraction = differing_fraction(image, baseline)
    assert fraction <= PIXEL_FRACTION_TOLERANCE, f"{fraction:.2%} of the pixels differ from {BASELINE}"


def test_the_comparison_sees_a_changed_picture():
    baseline = read_png(BASELINE)
    # The morph's mid frame moved by 8 pixels, as a wrong solve would move it.
    shifted = np.roll(baseline, 8, axis=1)
    assert differing_fraction(shifted, baseline) > PIXEL_FRACTION_TOLERANCE
    assert differing_fraction(baseline[:-1], baseline) == 1.0
    assert differing_fraction(baseline.copy(), baseline) == 0.0
