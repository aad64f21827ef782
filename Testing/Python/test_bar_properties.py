"""The paper's Figure 2 case on the sample data: the bar in Data/ bent into a half ring."""
import numpy as np
import pytest
from vtkmodules.util.numpy_support import vtk_to_numpy

from strainmorph import morph, read_mesh, time_steps


def cell_areas(mesh):
    xyz = vtk_to_numpy(mesh.GetPoints().GetData())
    areas = []
    for c in range(mesh.GetNumberOfCells()):
        ids = [mesh.GetCell(c).GetPointId(k) for k in range(mesh.GetCell(c).GetNumberOfPoints())]
        x, y = xyz[ids, 0], xyz[ids, 1]
        areas.append(0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(np.roll(x, -1), y)))
    return np.array(areas)


def sequence(alg):
    strains, areas = [], []
    for t in time_steps(alg):
        alg.UpdateTimeStep(t)
        out = alg.GetOutput()
        strains.append(np.stack([vtk_to_numpy(out.GetCellData().GetArray(n))
                                 for n in ("epsilon_x", "epsilon_y", "gamma_xy")], axis=1))
        areas.append(cell_areas(out))
    return np.array(strains), np.array(areas)  # frames x cells x 3, frames x cells


@pytest.mark.parametrize("name", ["bar", "bar_quad"])
def test_strain_field_bends_without_squeezing_and_linear_vertex_squeezes(data, name):
    source, target = read_mesh(data / f"{name}_source.vtu"), read_mesh(data / f"{name}_target.vtu")
    strains, areas = sequence(morph(source, target, interpolation="modified"))
    final = strains[-1]
    slack = 1e-3 * np.abs(final).max()
    direction = np.where(final >= 0.0, 1.0, -1.0)
    wrong_way = (direction[None] * np.diff(strains, axis=0) < -slack).any(axis=(0, 2))
    assert wrong_way.mean() <= 0.01, f"{wrong_way.sum()} of {len(wrong_way)} cells not monotone"
    bound = np.minimum(areas[0], areas[-1])
    assert (areas > 0).all(), "a cell inverted"
    assert (areas / bound).min() >= 0.95

    _, linear_areas = sequence(morph(source, target, method="linear-vertex"))
    assert (linear_areas / bound).min() < 0.95
