"""What the shape benchmarks measure of one outline pair: the meshing, the meshes' validity and
a morph of its frames (imported by random_shapes_bench.py and grid_shapes_bench.py)."""
import statistics
import time
from dataclasses import dataclass

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand

from strainmorph import isomorphic_meshes, morph


@dataclass
class PairFigures:
    points: int  # mesh points
    budget: int  # 2 x (source + target boundary points)
    angle: float  # the smaller of the two meshes' minimum angles, degrees
    mesh_time: float
    valid: bool  # identical triangles, every one counter-clockwise in both meshes
    morph_time: float
    unconverged: int  # frames
    inverted: int  # cells inverted, summed over the frames


def signed_areas(mesh, triangles):
    xy = vtk_to_numpy(mesh.GetPoints().GetData())[:, :2]
    u, v = xy[triangles[:, 1]] - xy[triangles[:, 0]], xy[triangles[:, 2]] - xy[triangles[:, 0]]
    return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]


def measure_pair(source, target, frames):
    """Meshes source and target (outline polydata) and morphs the meshes over frames time steps.
    Raises MorphError when the meshing refuses the pair."""
    start = time.perf_counter()
    source_mesh, target_mesh = isomorphic_meshes(source, target, warn=lambda _text: None)
    mesh_time = time.perf_counter() - start
    triangles = vtk_to_numpy(source_mesh.GetPolys().GetConnectivityArray()).reshape(-1, 3)
    valid = bool((vtk_to_numpy(target_mesh.GetPolys().GetConnectivityArray()).reshape(-1, 3) == triangles).all()
                 and all(signed_areas(m, triangles).min() > 0.0 for m in (source_mesh, target_mesh)))
    alg = morph(source_mesh, target_mesh, frames=frames)
    alg.AddObserver(vtkCommand.WarningEvent, lambda *_: None)
    morph_time, unconverged, inverted = 0.0, 0, 0
    for k in range(frames):
        start = time.perf_counter()
        alg.UpdateTimeStep(k / (frames - 1))
        morph_time += time.perf_counter() - start
        frame = alg.GetOutput()
        unconverged += 1 - frame.GetFieldData().GetArray("Converged").GetValue(0)
        inverted += int((signed_areas(frame, triangles) <= 0.0).sum())
    return PairFigures(
        points=source_mesh.GetNumberOfPoints(),
        budget=2 * (source.GetNumberOfPoints() + target.GetNumberOfPoints()),
        angle=min(m.GetFieldData().GetArray("MinimumAngle").GetValue(0) for m in (source_mesh, target_mesh)),
        mesh_time=mesh_time, valid=valid, morph_time=morph_time,
        unconverged=unconverged, inverted=inverted)


def summary(figures, refused):
    """The summary the shape benchmarks print of their pairs' figures (seed -> PairFigures) and
    of the seeds refused."""
    pairs = figures.values()
    angles = [pair.angle for pair in pairs]
    over = [seed for seed, pair in figures.items() if pair.points > pair.budget]
    unconverged = [(seed, pair.unconverged) for seed, pair in figures.items() if pair.unconverged]
    text = (f"refused {len(refused)}, invalid meshes {sum(not pair.valid for pair in pairs)}, over the budget "
            f"{len(over)} ({', '.join(map(str, over)) or 'none'})")
    if not figures:
        return text
    mesh_times = [pair.mesh_time for pair in pairs]
    morph_times = [pair.morph_time for pair in pairs]
    return (f"{text}, smaller minimum angle median {statistics.median(angles):.1f} worst {min(angles):.1f} deg "
            f"({sum(a >= 15.0 for a in angles)} pairs >= 15), meshing median {statistics.median(mesh_times):.2f} s "
            f"at most {max(mesh_times):.2f} s, morphs median {statistics.median(morph_times):.1f} s at most "
            f"{max(morph_times):.1f} s, unconverged frames {sum(n for _, n in unconverged)} in {len(unconverged)} "
            f"pairs ({', '.join(f'seed {s}: {n}' for s, n in unconverged) or 'none'}), pairs with an inverted cell "
            f"{sum(pair.inverted > 0 for pair in pairs)}")
