#!/usr/bin/env python3
"""Meshing and morphing of unusual outline pairs (prints figures; not a test): scales, offsets,
orientations, sampling and topologies that the sample letters do not have.

For each pair: whether the meshes are valid (identical triangles, all counter-clockwise in both),
the mesh points against the budget of 2 x (source + target boundary points), the smaller
minimum angle of the two meshes next to the smallest interior corner angle of the inputs (no
triangle in a corner can have a larger angle than the corner), the meshing time, then a morph
of 11 frames: its time, the cells inverted in any frame and the frames left unconverged. A
pair that cannot be meshed prints the filter's error. With --hard, also random jagged stars of
400 points, whose corners go down to hundredths of a degree.
Run with /usr/bin/python3 and the build's package on PYTHONPATH.
"""
import math
import sys
import time

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkCommand

from strainmorph import MorphError, isomorphic_meshes, morph, outline_polydata

FRAMES = 11


def circle(n, radius=1.0, centre=(0.0, 0.0)):
    return [(centre[0] + radius * math.cos(2 * math.pi * k / n),
             centre[1] + radius * math.sin(2 * math.pi * k / n)) for k in range(n)]


def hole(n, radius, centre=(0.0, 0.0)):
    return circle(n, radius, centre)[::-1]


def square(per_side, half=1.0):
    corners = [(-half, -half), (half, -half), (half, half), (-half, half)]
    points = []
    for (x0, y0), (x1, y1) in zip(corners, corners[1:] + corners[:1]):
        points += [(x0 + (x1 - x0) * k / per_side, y0 + (y1 - y0) * k / per_side) for k in range(per_side)]
    return points


def scaled(loop, factor, offset=(0.0, 0.0)):
    return [(x * factor + offset[0], y * factor + offset[1]) for x, y in loop]


def c_shape(gap, n=80):
    """An annulus sector open by gap radians on each side of the +x axis: a C."""
    outer = [(math.cos(a), math.sin(a)) for a in np.linspace(gap, 2 * math.pi - gap, n)]
    inner = [(0.6 * math.cos(a), 0.6 * math.sin(a)) for a in np.linspace(2 * math.pi - 1.7 * gap, 1.7 * gap, n)]
    return outer + inner


def spiral(turns=2, n=200):
    angles = np.linspace(0, 2 * math.pi * turns, n)
    outer = [((1 + 0.3 * a) * math.cos(a), (1 + 0.3 * a) * math.sin(a)) for a in angles]
    inner = [((0.8 * (1 + 0.3 * a) + 0.15) * math.cos(a), (0.8 * (1 + 0.3 * a) + 0.15) * math.sin(a))
             for a in angles[::-1]]
    return outer + inner


def jagged_star(n, rng):
    angles = np.sort(rng.uniform(0, 2 * math.pi, n))
    radii = rng.uniform(0.3, 1.0, n)
    return list(zip(radii * np.cos(angles), radii * np.sin(angles)))


def cases(hard):
    pairs = {
        "circle -> square": ([circle(40)], [square(10)]),
        "scale 1e-6": ([scaled(circle(40), 1e-6)], [scaled(square(10), 1e-6)]),
        "scale 1e6": ([scaled(circle(40), 1e6)], [scaled(square(10), 1e6)]),
        "offset 1e7": ([scaled(circle(40), 1, (1e7, 1e7))], [scaled(square(10), 1, (1e7, -1e7))]),
        "sizes 1 : 1000": ([circle(40)], [scaled(square(10), 1000)]),
        "clockwise loops": ([circle(40)[::-1]], [square(10)[::-1]]),
        "triangle -> circle": ([[(0, 0), (1, 0), (0.5, 0.8)]], [circle(60)]),
        "sliver 100:1 -> circle": ([[(0, 0), (100, 0), (100, 1), (0, 1)]], [circle(50)]),
        "circle 3000 -> square": ([circle(3000)], [square(750)]),
        "coarse circle -> square": ([circle(12)], [square(30)]),
        "ring -> disc": ([circle(40), hole(20, 0.4)], [circle(40)]),
        "disc -> ring": ([circle(40)], [circle(40), hole(20, 0.4)]),
        "2 holes -> 1 hole": ([circle(60, 2), hole(16, 0.4, (-0.8, 0)), hole(16, 0.4, (0.8, 0))],
                              [square(15, 2), hole(16, 0.5)]),
        "holes across": ([circle(40, 2), hole(20, 0.3, (1.2, 0))], [square(10, 2), hole(20, 0.3, (-1.2, 0))]),
        "C gap 0.002 -> circle": ([c_shape(0.002)], [circle(80)]),
        "C -> wider C": ([c_shape(0.002)], [scaled(c_shape(0.01), 1.5)]),
        "spiral -> circle": ([spiral()], [circle(100, 5)]),
        "a point repeated": ([circle(40)[:6] + circle(40)[5:]], [square(10)]),
    }
    rng = np.random.default_rng(3)
    sizes = (50, 400) if hard else (50,)
    for n in sizes:
        a, b = jagged_star(n, rng), jagged_star(n, rng)
        pairs[f"jagged stars {n}"] = ([a], [[(3 * x, y) for x, y in b]])
    return pairs


def triangles_of(mesh):
    points = vtk_to_numpy(mesh.GetPoints().GetData())[:, :2]
    cells = mesh.GetPolys() if mesh.IsA("vtkPolyData") else mesh.GetCells()
    return points, vtk_to_numpy(cells.GetConnectivityArray()).reshape(-1, 3)


def twice_areas(points, triangles):
    a, b, c = (points[triangles[:, k]] for k in range(3))
    u, v = b - a, c - a
    return u[:, 0] * v[:, 1] - u[:, 1] * v[:, 0]


def smallest_corner_angle(loops):
    """The smallest interior angle, in degrees, over the corners of the loops (the first loop the
    outer one, the others holes; either orientation)."""
    smallest = 360.0
    for index, loop in enumerate(loops):
        p = np.asarray(loop, dtype=float)
        twice_area = np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1])
        if (twice_area > 0) != (index == 0):  # outer counter-clockwise, holes clockwise
            p = p[::-1]
        after, before = np.roll(p, -1, axis=0) - p, np.roll(p, 1, axis=0) - p
        # The turn from the next corner to the previous one, counter-clockwise: the shape's side.
        cross = after[:, 0] * before[:, 1] - after[:, 1] * before[:, 0]
        angles = np.degrees(np.arctan2(cross, (after * before).sum(1))) % 360.0
        smallest = min(smallest, float(angles.min()))
    return smallest


def measure(name, source_loops, target_loops):
    start = time.perf_counter()
    try:
        source, target = isomorphic_meshes(outline_polydata(source_loops), outline_polydata(target_loops),
                                           warn=lambda _text: None)
    except MorphError as error:
        print(f"{name:24} refused: {error}")
        return
    mesh_time = time.perf_counter() - start
    (ps, ts), (pt, tt) = triangles_of(source), triangles_of(target)
    valid = (ts == tt).all() and (twice_areas(ps, ts) > 0).all() and (twice_areas(pt, tt) > 0).all()
    angle = min(m.GetFieldData().GetArray("MinimumAngle").GetTuple1(0) for m in (source, target))
    corner = min(smallest_corner_angle(source_loops), smallest_corner_angle(target_loops))
    budget = 2 * (sum(map(len, source_loops)) + sum(map(len, target_loops)))
    alg = morph(source, target, frames=FRAMES)
    alg.AddObserver(vtkCommand.WarningEvent, lambda *_: None)  # counted below instead
    start = time.perf_counter()
    inverted = unconverged = 0
    for k in range(FRAMES):
        alg.UpdateTimeStep(k / (FRAMES - 1))
        output = alg.GetOutput()
        points, triangles = triangles_of(output)
        inverted += int((twice_areas(points, triangles) <= 0).sum())
        unconverged += output.GetFieldData().GetArray("Converged").GetTuple1(0) == 0
    print(f"{name:24} {'yes' if valid else 'NO':>5} {ps.shape[0]:>6} {budget:>6} {angle:>6.1f} {corner:>6.1f} "
          f"{mesh_time:>6.2f} {time.perf_counter() - start:>7.2f} {inverted:>8} {unconverged:>6}")


def main():
    print(f"{'pair':24} {'valid':>5} {'points':>6} {'budget':>6} {'angle':>6} {'corner':>6} "
          f"{'mesh_s':>6} {'morph_s':>7} {'inverted':>8} {'unconv':>6}")
    for name, (source, target) in cases("--hard" in sys.argv[1:]).items():
        measure(name, source, target)


if __name__ == "__main__":
    main()
