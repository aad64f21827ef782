#!/usr/bin/env python3
"""Meshing and morphing of random shapes (prints figures; not a test): how the tool does on
inputs nobody tuned it on.

Each shape is star-shaped around the origin with a wavy outline (radius 1 plus up to three
harmonics of orders 2-14 and amplitudes 0.1-0.6, clipped at 0.3; 5-300 outline points) and
0-2 round holes of 4-30 points placed at random inside; the two shapes of a pair are drawn
independently, so their hole counts often differ (slits). For each pair: boundary points and
holes of each shape, mesh points against the budget of 2 x (source + target boundary points),
the smaller minimum angle, the meshing time, whether both meshes are valid (identical
triangles, every one counter-clockwise in both), then a morph of 11 frames: its time and the
frames left unconverged. A summary ends the run.
Usage: random_shapes_bench.py [pairs, default 30] [first seed, default 100].
Run with /usr/bin/python3 and the build's package on PYTHONPATH.
"""
import math
import random
import sys

from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

from pair_measure import measure_pair, summary
from strainmorph import MorphError

FRAMES = 11


def add_loop(points, polys, loop):
    polys.InsertNextCell(len(loop))
    for x, y in loop:
        polys.InsertCellPoint(points.InsertNextPoint(x, y, 0.0))


def random_shape(rng):
    """A wavy star-shaped outline with 0-2 holes; returns it and its hole count."""
    count = rng.randint(5, 300)
    harmonics = [(rng.randint(2, 14), rng.uniform(0.1, 0.6), rng.uniform(0.0, 2 * math.pi))
                 for _ in range(rng.randint(1, 3))]
    outline, smallest = [], math.inf
    for k in range(count):
        angle = 2 * math.pi * k / count
        radius = max(0.3, 1.0 + sum(a * math.sin(m * angle + p) for m, a, p in harmonics))
        smallest = min(smallest, radius)
        outline.append((radius * math.cos(angle) * rng.uniform(0.98, 1.02), radius * math.sin(angle)))
    points, polys = vtkPoints(), vtkCellArray()
    add_loop(points, polys, outline)
    holes = []
    for _ in range(rng.choice([0, 0, 1, 1, 2])):
        radius = smallest * rng.uniform(0.1, 0.25)
        for _attempt in range(20):
            centre = (rng.uniform(-0.5, 0.5) * smallest, rng.uniform(-0.5, 0.5) * smallest)
            inside = math.hypot(*centre) + radius < 0.8 * smallest
            apart = all(math.hypot(centre[0] - c[0], centre[1] - c[1]) > radius + r + 0.05 for c, r in holes)
            if inside and apart:
                holes.append((centre, radius))
                break
    for (cx, cy), radius in holes:
        n = rng.randint(4, 30)
        add_loop(points, polys, [(cx + radius * math.cos(-2 * math.pi * k / n), cy + radius * math.sin(-2 * math.pi * k / n))
                                 for k in range(n)])
    shape = vtkPolyData()
    shape.SetPoints(points)
    shape.SetPolys(polys)
    return shape, len(holes)


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 30
    first_seed = int(sys.argv[2]) if len(sys.argv) > 2 else 100
    print(f"{'seed':>5} {'bdry':>8} {'holes':>5} {'points':>6} {'budget':>6} {'angle':>5} {'mesh_s':>6} "
          f"{'valid':>5} {'morph_s':>7} {'unconv':>6}")
    figures, refused = {}, []
    for seed in range(first_seed, first_seed + count):
        rng = random.Random(seed)
        (source, holes_s), (target, holes_t) = random_shape(rng), random_shape(rng)
        boundary = (source.GetNumberOfPoints(), target.GetNumberOfPoints())
        try:
            pair = measure_pair(source, target, FRAMES)
        except MorphError as error:
            refused.append(seed)
            print(f"{seed:5d} {boundary[0]:4d},{boundary[1]:<3d} {holes_s},{holes_t}    refused: {error}", flush=True)
            continue
        figures[seed] = pair
        print(f"{seed:5d} {boundary[0]:4d},{boundary[1]:<3d} {holes_s},{holes_t:<3d} {pair.points:6d} {pair.budget:6d} "
              f"{pair.angle:5.1f} {pair.mesh_time:6.2f} {'yes' if pair.valid else 'NO':>5} {pair.morph_time:7.1f} "
              f"{pair.unconverged:6d}", flush=True)
    print(f"summary over {count} pairs: {summary(figures, refused)}")


if __name__ == "__main__":
    main()
