"""Pictures of a morph without an X server: each frame flat-shaded by a strain component, and a
contact sheet, drawn with matplotlib."""
from __future__ import annotations

import math
import os
import pathlib
from typing import List, Sequence, Tuple

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm

from .series import MorphError, time_steps

#: Frames shown on the contact sheet.
CONTACT_SHEET_FRAMES = 12

#: The cell arrays a picture can show: the strains, the strain mismatch and the area ratio.
PICTURE_ARRAYS = ("epsilon_x", "epsilon_y", "gamma_xy", "strain_mismatch", "area_ratio")


def colour_scale(component: str, frames: Sequence[Tuple[object, np.ndarray]]) -> Tuple[str, float, float]:
    """The colour map and range of one picture sequence: strains symmetric about 0, the area
    ratio about 1 (both diverging), the mismatch from 0 (sequential)."""
    if component == "strain_mismatch":
        return "viridis", 0.0, max(float(values.max()) for _, values in frames) or 1.0
    centre = 1.0 if component == "area_ratio" else 0.0
    extreme = max(float(np.abs(values - centre).max()) for _, values in frames) or 1.0
    return "coolwarm", centre - extreme, centre + extreme


def _plane_axes(xyz: np.ndarray) -> Tuple[int, int]:
    """The two world axes of the coordinate plane the points lie in, as the filters read them:
    (x, y) for constant z, else (z, x) for constant y, (y, z) for constant x."""
    extent = np.ptp(xyz, axis=0)
    for normal in (2, 1, 0):
        if extent[normal] <= 1e-9 * np.linalg.norm(extent):
            return (normal + 1) % 3, (normal + 2) % 3
    return 0, 1


def _frame_polygons(alg: vtkAlgorithm, t: float, component: str):
    if not alg.UpdateTimeStep(t):
        raise MorphError(f"the morph failed at t = {t}")
    frame = alg.GetOutputDataObject(0)
    values = frame.GetCellData().GetArray(component)
    if values is None:
        raise MorphError(f"the frames have no cell array {component!r}")
    xyz = vtk_to_numpy(frame.GetPoints().GetData())
    xy = xyz[:, list(_plane_axes(xyz))].copy()
    polygons = []
    for c in range(frame.GetNumberOfCells()):
        cell = frame.GetCell(c)
        polygons.append(xy[[cell.GetPointId(k) for k in range(cell.GetNumberOfPoints())]])
    return polygons, vtk_to_numpy(values).copy()


def render_frames(alg: vtkAlgorithm, directory: os.PathLike | str, component: str = "epsilon_x") -> List[pathlib.Path]:
    """Draws every time step of alg as ``frame_<k>.png`` in directory, cells coloured by
    component (one of PICTURE_ARRAYS) with one colour range (colour_scale) and one view for the
    whole sequence, plus ``contact_sheet.png``. Returns the paths written, the contact sheet
    last."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    from matplotlib.collections import PolyCollection

    directory = pathlib.Path(directory)
    directory.mkdir(parents=True, exist_ok=True)
    times = time_steps(alg)
    frames = [_frame_polygons(alg, t, component) for t in times]
    colour_map, low_value, high_value = colour_scale(component, frames)
    corners = np.concatenate([np.concatenate(polygons) for polygons, _ in frames])
    low, high = corners.min(axis=0), corners.max(axis=0)
    margin = 0.03 * float((high - low).max())

    def draw(axis, polygons, values, title):
        collection = PolyCollection(polygons, array=values, cmap=colour_map, edgecolor="0.25", linewidth=0.2)
        collection.set_clim(low_value, high_value)
        axis.add_collection(collection)
        axis.set_xlim(low[0] - margin, high[0] + margin)
        axis.set_ylim(low[1] - margin, high[1] + margin)
        axis.set_aspect("equal")
        axis.set_axis_off()
        axis.set_title(title, fontsize=9)
        return collection

    written = []
    for k, ((polygons, values), t) in enumerate(zip(frames, times)):
        figure, axis = plt.subplots(figsize=(5, 5))
        collection = draw(axis, polygons, values, f"t = {t:.3f}")
        figure.colorbar(collection, ax=axis, shrink=0.7, label=component)
        path = directory / f"frame_{k:04d}.png"
        figure.savefig(path, dpi=90)
        plt.close(figure)
        written.append(path)

    chosen = sorted({round(i * (len(frames) - 1) / (CONTACT_SHEET_FRAMES - 1)) for i in range(CONTACT_SHEET_FRAMES)})
    columns = min(6, len(chosen))
    rows = math.ceil(len(chosen) / columns)
    figure, axes = plt.subplots(rows, columns, figsize=(2.6 * columns, 2.6 * rows), squeeze=False)
    for axis in axes.flat:
        axis.set_axis_off()
    for axis, k in zip(axes.flat, chosen):
        collection = draw(axis, frames[k][0], frames[k][1], f"t = {times[k]:.2f}")
    figure.colorbar(collection, ax=axes, shrink=0.6, label=component)
    sheet = directory / "contact_sheet.png"
    figure.savefig(sheet, dpi=90)
    plt.close(figure)
    written.append(sheet)
    return written
