"""Strain-versus-time curves of chosen cells (the paper's Figure 3), as arrays and as a plot."""
from __future__ import annotations

import os
from typing import Dict, Sequence

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm

from .series import MorphError, time_steps

COMPONENTS = ("epsilon_x", "epsilon_y", "gamma_xy")


def strain_curves(alg: vtkAlgorithm, cell_ids: Sequence[int]) -> Dict[str, np.ndarray]:
    """Runs every time step of a morph and returns its strain curves.

    The result maps "time" to the frame times (#frames) and each of epsilon_x, epsilon_y and
    gamma_xy to an array #frames by len(cell_ids). Raises MorphError for a cell id out of range
    or a morph that fails.
    """
    times = time_steps(alg)
    curves = {name: np.empty((len(times), len(cell_ids))) for name in COMPONENTS}
    for k, t in enumerate(times):
        if not alg.UpdateTimeStep(t):
            raise MorphError(f"the morph failed at t = {t}")
        cells = alg.GetOutputDataObject(0).GetCellData()
        for name in COMPONENTS:
            values = vtk_to_numpy(cells.GetArray(name))
            bad = [c for c in cell_ids if not 0 <= c < len(values)]
            if bad:
                raise MorphError(f"cell id {bad[0]} is out of range: the mesh has {len(values)} cells")
            curves[name][k] = values[list(cell_ids)]
    curves["time"] = np.array(times)
    return curves


def plot_strain_curves(
    panels: Dict[str, Dict[str, np.ndarray]], cell_ids: Sequence[int], path: os.PathLike | str
) -> None:
    """Writes a figure with one panel per entry of panels (title -> strain_curves result)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    figure, axes = plt.subplots(1, len(panels), figsize=(5.5 * len(panels), 4), sharey=True, squeeze=False)
    styles = {"epsilon_x": "-", "epsilon_y": "--", "gamma_xy": ":"}
    labels = {"epsilon_x": "εx", "epsilon_y": "εy", "gamma_xy": "γxy"}
    for axis, (title, curves) in zip(axes[0], panels.items()):
        for column, cell in enumerate(cell_ids):
            colour = f"C{column}"
            for name in COMPONENTS:
                axis.plot(curves["time"], curves[name][:, column], styles[name], color=colour,
                          label=f"cell {cell} {labels[name]}")
        axis.set_title(title)
        axis.set_xlabel("t")
        axis.axhline(0.0, color="0.7", linewidth=0.5)
    axes[0][0].set_ylabel("strain")
    axes[0][-1].legend(fontsize=7, ncol=len(cell_ids))
    figure.tight_layout()
    figure.savefig(path, dpi=120)
    plt.close(figure)
