#!/usr/bin/env python3
"""Meshing and morphing of shapes unlike the other benchmarks' (prints figures; not a test):
polyominoes (right angles, branches, holes), rectangular plates with 0-6 round holes, and the
two against each other, optionally with random anchors.

A polyomino is a connected set of 8-60 cells of a random grid grown from its centre (sets
whose boundary passes twice through a corner are drawn again), its outline's straight runs
sampled 1, 2 or 4 times per cell; a plate is a 2-6 by 1-3 rectangle with 2-12 points a side and
holes of 4-24 points placed at random apart from each other. Seeds cycle through polyomino
pairs, plate pairs and a polyomino against a plate. With --anchors, 2-5 anchors on the outer
loops, at random points of each in the same cyclic order: a correspondence unrelated to the
shapes' arc length, as a user's can be. For each pair: the hole counts, boundary points, mesh
points against the budget of 2 x (source + target boundary points), the smaller minimum angle,
the meshing time, whether both meshes are valid (identical triangles, every one counter-clockwise
in both), then a morph of 11 frames: its time, the frames left unconverged and the cells
inverted in any frame. A summary ends the run.
Usage: grid_shapes_bench.py [pairs, default 30] [first seed, default 1] [--anchors].
Run with /usr/bin/python3 and the build's package on PYTHONPATH.
"""
import math
import random
import sys

import numpy as np
from vtkmodules.vtkCommonCore import vtkIntArray, vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

from pair_measure import measure_pair, summary
from strainmorph import MorphError

FRAMES = 11
STEPS = ((0, -1), (1, 0), (0, 1), (-1, 0))


def outline_polydata(loops, anchors=None):
    """Polygon cells of loops; anchors maps (loop, point) to an AnchorId."""
    points, polys, ids = vtkPoints(), vtkCellArray(), vtkIntArray()
    ids.SetName("AnchorId")
    for l, loop in enumerate(loops):
        polys.InsertNextCell(len(loop))
        for k, (x, y) in enumerate(loop):
            polys.InsertCellPoint(points.InsertNextPoint(x, y, 0.0))
            ids.InsertNextValue(anchors.get((l, k), -1) if anchors else -1)
    shape = vtkPolyData()
    shape.SetPoints(points)
    shape.SetPolys(polys)
    if anchors:
        shape.GetPointData().AddArray(ids)
    return shape


def polyomino(rng, n, cells):
    """The loops of a connected set of cells of an n x n grid (outer loop first), or None when
    its boundary passes twice through a corner."""
    grid = np.zeros((n + 2, n + 2), bool)
    centre = n // 2 + 1
    grid[centre, centre] = True
    members = [(centre, centre)]
    while len(members) < min(cells, int(0.6 * n * n)):
        i, j = rng.choice(members)
        di, dj = rng.choice(STEPS)
        if 1 <= i + di <= n and 1 <= j + dj <= n and not grid[i + di, j + dj]:
            grid[i + di, j + dj] = True
            members.append((i + di, j + dj))
    # Boundary edges with their cell on the left.
    following = {}
    for i, j in members:
        corners = ((i, j), (i + 1, j), (i + 1, j + 1), (i, j + 1))
        for side, (di, dj) in enumerate(STEPS):
            if not grid[i + di, j + dj]:
                following.setdefault(corners[side], []).append(corners[(side + 1) % 4])
    if any(len(ends) > 1 for ends in following.values()):
        return None
    loops, seen = [], set()
    for start in following:
        if start in seen:
            continue
        corners, point = [], start
        while point not in seen:
            seen.add(point)
            corners.append(point)
            point = following[point][0]
        corners = [c for k, c in enumerate(corners)
                   if (c[0] - corners[k - 1][0]) * (corners[(k + 1) % len(corners)][1] - c[1])
                   != (c[1] - corners[k - 1][1]) * (corners[(k + 1) % len(corners)][0] - c[0])]
        per_cell = rng.choice([1, 1, 2, 4])
        loop = []
        for k, (x0, y0) in enumerate(corners):
            x1, y1 = corners[(k + 1) % len(corners)]
            steps = int(round(math.hypot(x1 - x0, y1 - y0) * per_cell))
            loop += [(x0 + (x1 - x0) * s / steps, y0 + (y1 - y0) * s / steps) for s in range(steps)]
        loops.append(loop)
    loops.sort(key=lambda loop: -abs(sum(x0 * y1 - x1 * y0 for (x0, y0), (x1, y1)
                                         in zip(loop, loop[1:] + loop[:1]))))
    return loops


def random_polyomino(rng):
    while True:
        loops = polyomino(rng, rng.randint(6, 14), rng.randint(8, 60))
        if loops:
            return loops


def plate(rng, holes):
    """A rectangle with up to holes round holes (fewer when they do not fit apart)."""
    width, height, m = rng.uniform(2, 6), rng.uniform(1, 3), rng.randint(2, 12)
    w, h = width / 2, height / 2
    outer = ([(-w + width * k / m, -h) for k in range(m)] + [(w, -h + height * k / m) for k in range(m)] +
             [(w - width * k / m, h) for k in range(m)] + [(-w, h - height * k / m) for k in range(m)])
    placed = []
    for _ in range(holes):
        for _attempt in range(50):
            r = rng.uniform(0.08, 0.3) * min(width, height)
            x, y = rng.uniform(-w + r + 0.1, w - r - 0.1), rng.uniform(-h + r + 0.1, h - r - 0.1)
            if all(math.hypot(x - a, y - b) > r + s + 0.1 for a, b, s in placed):
                placed.append((x, y, r))
                break
    loops = [outer]
    for x, y, r in placed:
        k = rng.randint(4, 24)
        loops.append([(x + r * math.cos(-2 * math.pi * i / k), y + r * math.sin(-2 * math.pi * i / k))
                      for i in range(k)])
    return loops


def shape_pair(rng, seed):
    kind = ("polyominoes", "plates", "mixed")[seed % 3]
    if kind == "polyominoes":
        return kind, random_polyomino(rng), random_polyomino(rng)
    if kind == "plates":
        return kind, plate(rng, rng.randint(0, 6)), plate(rng, rng.randint(0, 6))
    return kind, random_polyomino(rng), plate(rng, rng.randint(0, 3))


def random_anchors(rng, source_loops, target_loops):
    """2-5 anchors at random points of the outer loops, in the same cyclic order on both."""
    count = rng.randint(2, 5)
    on_source = sorted(rng.sample(range(len(source_loops[0])), count))
    on_target = sorted(rng.sample(range(len(target_loops[0])), count))
    turn = rng.randrange(count)
    on_target = on_target[turn:] + on_target[:turn]
    return ({(0, k): a for a, k in enumerate(on_source)}, {(0, k): a for a, k in enumerate(on_target)})


def main():
    arguments = [a for a in sys.argv[1:] if not a.startswith("--")]
    anchored = "--anchors" in sys.argv
    count = int(arguments[0]) if arguments else 30
    first_seed = int(arguments[1]) if len(arguments) > 1 else 1
    print(f"{'seed':>5} {'kind':>11} {'holes':>5} {'bdry':>8} {'points':>6} {'budget':>6} {'angle':>5} "
          f"{'mesh_s':>6} {'valid':>5} {'morph_s':>7} {'unconv':>6} {'inverted':>8}")
    figures, refused = {}, []
    for seed in range(first_seed, first_seed + count):
        rng = random.Random(seed)
        kind, source_loops, target_loops = shape_pair(rng, seed)
        anchors = random_anchors(rng, source_loops, target_loops) if anchored else (None, None)
        source = outline_polydata(source_loops, anchors[0])
        target = outline_polydata(target_loops, anchors[1])
        holes = f"{len(source_loops) - 1},{len(target_loops) - 1}"
        boundary = (source.GetNumberOfPoints(), target.GetNumberOfPoints())
        try:
            pair = measure_pair(source, target, FRAMES)
        except MorphError as error:
            refused.append(seed)
            print(f"{seed:5d} {kind:>11} {holes:>5} refused: {error}", flush=True)
            continue
        figures[seed] = pair
        print(f"{seed:5d} {kind:>11} {holes:>5} {boundary[0]:4d},{boundary[1]:<3d} {pair.points:6d} {pair.budget:6d} "
              f"{pair.angle:5.1f} {pair.mesh_time:6.2f} {'yes' if pair.valid else 'NO':>5} {pair.morph_time:7.2f} "
              f"{pair.unconverged:6d} {pair.inverted:8d}", flush=True)
    print(f"summary over {count} pairs{' with anchors' if anchored else ''}: {summary(figures, refused)}")


if __name__ == "__main__":
    main()
