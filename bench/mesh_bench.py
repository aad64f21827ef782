#!/usr/bin/env python3
"""Benchmark of vtkIsomorphicMeshFilter (prints figures; not a test).

For the sample letter pairs and for random (smooth) star-shaped pairs of 1,000 boundary points:
boundary points of each shape, Steiner points, triangles, patches, the minimum angle in each
mesh and the time; "budget" is the target of at most 2 x (source + target boundary points).
Then a summary over all ordered pairs of the sample letters: the median and the worst of the
smaller minimum angle of the two meshes, the pairs reaching 15 degrees, the pairs over the
point budget, and the slowest. With --inner-anchors, only that summary, each pair given two
inner anchors: two interior vertices (chosen at random, seeded by the pair) of its own meshes
without them, at their places in each mesh, so that the anchors correspond as a map does. With
--threads N, the filter meshes on N threads (default 0 = one per core, the filter's default;
the meshes are the same). With --stars N, N star pairs instead of 3, then the slowest. The
stars' times are the fastest of 3 runs (this machine's timings vary from run to run). With
--dense, only pairs whose edges are split evenly until each outline has about 1,000 points
(every input point kept, the same shapes): sample letters (also at 500 and 2,000 points),
glyphs and random shapes of random_shapes_bench.py, and smooth wavy outlines sampled at 1,000
points (as contours traced from images are: curves, not straight runs), the 1,000-point target
on shapes less kind than the stars; then the fastest, median and slowest time and the angles.
With --fine, the summary over the letter pairs at target edge lengths of 4 % and 1.4 % of the
source letter's height (points and times too; no point budget at a requested spacing), rows for
three pairs at 0.25 % (about 40,000 points), and rows for four letter pairs whose outlines are
split to 5,000 points each, at the automatic density.
Run with /usr/bin/python3 and the build's package on PYTHONPATH.
"""
import itertools
import math
import pathlib
import random
import statistics
import sys
import time

from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

from random_shapes_bench import random_shape
from strainmorph import glyph_polydata, outline_polydata, read_mesh, vtkIsomorphicMeshFilter, with_inner_anchors

DATA = pathlib.Path(__file__).resolve().parents[1] / "Data"
THREADS = 0
STARS = 3
PAIRS = ["OD", "DO", "CS", "SC", "PO", "PD", "AD", "AP", "BB", "ZC", "SZ", "OC", "AB", "BA", "CB", "ZA"]
DENSE_PAIRS = ["OD", "CS", "BO", "AB", "SZ", "ZA"]
DENSE_OTHER_SIZES = [("A", "B", 500), ("C", "S", 500), ("O", "D", 2000), ("S", "Z", 2000)]
DENSE_GLYPHS = [("2 Serif", "8 Serif"), ("M Serif", "6 Sans"), ("o Serif", "3 Sans Mono"), ("H Sans", "T Serif")]
DENSE_RANDOM_SEEDS = [3031, 3035, 3040, 3047]
DENSE_WAVY_SEEDS = [1, 2, 3, 4, 5, 6]
FINE_FRACTIONS = [0.04, 0.014]
FINEST_PAIRS, FINEST_FRACTION = ["OD", "CS", "AB"], 0.0025
LARGE_PAIRS, LARGE_POINTS = ["OD", "CS", "AB", "SZ"], 5000


def star(n, seed):
    """A star-shaped outline of n points: radius 1 plus a few random harmonics."""
    rng = random.Random(seed)
    harmonics = [(rng.randint(2, 7), rng.uniform(0.05, 0.2), rng.uniform(0, 2 * math.pi)) for _ in range(3)]
    points, polys = vtkPoints(), vtkCellArray()
    polys.InsertNextCell(n)
    for k in range(n):
        angle = 2 * math.pi * k / n
        r = 1.0 + sum(a * math.sin(m * angle + p) for m, a, p in harmonics)
        polys.InsertCellPoint(points.InsertNextPoint(r * math.cos(2 * math.pi * k / n), r * math.sin(2 * math.pi * k / n), 0))
    shape = vtkPolyData()
    shape.SetPoints(points)
    shape.SetPolys(polys)
    return shape


def wavy(rng, n, amplitude):
    """A smooth wavy outline of n points: radius 1 plus 2-4 harmonics of orders 2-8 and amplitudes
    0.05 to amplitude, stretched along x by 0.5-2."""
    harmonics = [(rng.randint(2, 8), rng.uniform(0.05, amplitude), rng.uniform(0, 2 * math.pi))
                 for _ in range(rng.randint(2, 4))]
    stretch = rng.uniform(0.5, 2.0)
    points, polys = vtkPoints(), vtkCellArray()
    polys.InsertNextCell(n)
    for k in range(n):
        angle = 2 * math.pi * k / n
        r = max(0.3, 1 + sum(a * math.sin(m * angle + p) for m, a, p in harmonics))
        polys.InsertCellPoint(points.InsertNextPoint(stretch * r * math.cos(angle), r * math.sin(angle), 0))
    shape = vtkPolyData()
    shape.SetPoints(points)
    shape.SetPolys(polys)
    return shape


def letter(c):
    """The sample letter c's outline (Data/letter_c.vtp)."""
    return read_mesh(DATA / f"letter_{c}.vtp")


def mesh(source, target, edge_length=0.0):
    """The meshing filter run on source and target (at that target edge length, 0 = automatic),
    and its time in seconds."""
    alg = vtkIsomorphicMeshFilter()
    alg.SetInputData(0, source)
    alg.SetInputData(1, target)
    alg.SetNumberOfThreads(THREADS)
    alg.SetTargetEdgeLength(edge_length)
    start = time.perf_counter()
    alg.Update()
    return alg, time.perf_counter() - start


def smaller_minimum_angle(alg):
    return min(alg.GetOutput(k).GetFieldData().GetArray("MinimumAngle").GetValue(0) for k in (0, 1))


def measure(name, source, target, runs=1, edge_length=0.0):
    """Prints a pair's row (the fastest of runs); returns that time and the smaller minimum angle
    (0 when the meshing failed). At a requested edge length there is no point budget."""
    alg, elapsed = mesh(source, target, edge_length)
    for _ in range(runs - 1):
        elapsed = min(elapsed, mesh(source, target, edge_length)[1])
    mesh_s, mesh_t = alg.GetOutput(0), alg.GetOutput(1)
    ns, nt = source.GetNumberOfPoints(), target.GetNumberOfPoints()
    if mesh_s.GetNumberOfPoints() == 0:
        print(f"{name:>22} {ns:6d} {nt:6d}   failed ({elapsed:.3f} s)")
        return elapsed, 0.0
    fields_s, fields_t = mesh_s.GetFieldData(), mesh_t.GetFieldData()
    points = mesh_s.GetNumberOfPoints()
    print(f"{name:>22} {ns:6d} {nt:6d} {points:7d} {2 * (ns + nt):7d} {fields_s.GetArray('SteinerPoints').GetValue(0):8d} "
          f"{mesh_s.GetNumberOfCells():9d} {fields_s.GetArray('Patches').GetValue(0):7d} "
          f"{fields_s.GetArray('MinimumAngle').GetValue(0):7.1f} {fields_t.GetArray('MinimumAngle').GetValue(0):7.1f} {elapsed:8.3f}")
    return elapsed, smaller_minimum_angle(alg)


def start_table():
    """Prints the table's header, then meshes a small pair so that no row pays the one-off costs."""
    print(f"{'pair':>22} {'bnd_s':>6} {'bnd_t':>6} {'points':>7} {'budget':>7} {'steiner':>8} {'triangles':>9} "
          f"{'patches':>7} {'angle_s':>7} {'angle_t':>7} {'time_s':>8}")
    mesh(star(20, 0), star(20, 1))


def main():
    start_table()
    for pair in PAIRS:
        measure(f"{pair[0]} -> {pair[1]}", letter(pair[0]), letter(pair[1]))
    star_times = [measure(f"star1000 {seed}", star(1000, 2 * seed), star(1000, 2 * seed + 1), runs=3)[0]
                  for seed in range(STARS)]
    threads = "one thread per core" if THREADS == 0 else f"{THREADS} thread{'s' if THREADS > 1 else ''}"
    print(f"\n{STARS} star pairs of 1,000 points on {threads}: slowest {max(star_times):.3f} s, "
          f"median {statistics.median(star_times):.3f} s")
    summarize_letter_pairs()


def subdivided(shape, count):
    """shape with each edge split into equal pieces, about count points in all, every point kept."""
    xy = vtk_to_numpy(shape.GetPoints().GetData())[:, :2]
    cells = shape.GetPolys() if shape.GetPolys().GetNumberOfCells() else shape.GetLines()
    offsets, ids = vtk_to_numpy(cells.GetOffsetsArray()), vtk_to_numpy(cells.GetConnectivityArray())
    loops = [xy[ids[offsets[c]:offsets[c + 1]]] for c in range(cells.GetNumberOfCells())]
    perimeter = sum(math.dist(loop[i], loop[i - 1]) for loop in loops for i in range(len(loop)))
    rings = []
    for loop in loops:
        ring = []
        for i in range(len(loop)):
            a, b = loop[i], loop[(i + 1) % len(loop)]
            pieces = max(1, round(count * math.dist(a, b) / perimeter))
            ring += [a + (b - a) * k / pieces for k in range(pieces)]
        rings.append(ring)
    return outline_polydata(rings)


def dense_pairs():
    """Pairs whose outlines are split evenly to about 1,000 points each (letters also to 500
    and 2,000): sample letters, glyphs and random shapes of random_shapes_bench.py; and smooth
    wavy pairs of 1,000 points."""
    def dense_letter(c, count):
        return subdivided(letter(c), count)

    def glyph(c, font):
        return subdivided(glyph_polydata(c, "DejaVu " + font), 1000)

    cases = [(f"{a} -> {b}", lambda a=a, b=b: (dense_letter(a, 1000), dense_letter(b, 1000))) for a, b in DENSE_PAIRS]
    cases += [(f"{a} -> {b} {count}", lambda a=a, b=b, count=count: (dense_letter(a, count), dense_letter(b, count)))
              for a, b, count in DENSE_OTHER_SIZES]
    cases += [(f"{a} -> {b}", lambda a=a, b=b: (glyph(*a.split(" ", 1)), glyph(*b.split(" ", 1))))
              for a, b in DENSE_GLYPHS]
    for seed in DENSE_RANDOM_SEEDS:
        def random_pair(seed=seed):
            rng = random.Random(seed)
            (source, _), (target, _) = random_shape(rng), random_shape(rng)
            return subdivided(source, 1000), subdivided(target, 1000)
        cases.append((f"random {seed}", random_pair))
    for seed in DENSE_WAVY_SEEDS:
        def wavy_pair(seed=seed):
            rng = random.Random(seed)
            return wavy(rng, 1000, 0.6), wavy(rng, 1000, 0.6)
        cases.append((f"wavy {seed}", wavy_pair))
    start_table()
    times, angles = zip(*(measure(name, *make()) for name, make in cases))
    print(f"\n{len(times)} pairs of about 1,000 points (letters also 500 and 2,000): fastest {min(times):.3f} s, "
          f"median {statistics.median(times):.3f} s, slowest {max(times):.3f} s, {sum(t < 0.2 for t in times)} "
          f"under 0.2 s; smaller minimum angle median {statistics.median(angles):.1f}, "
          f"{sum(a >= 15.0 for a in angles)} pairs >= 15")


def anchored_by_own_map(source, target, seed):
    """source and target with two inner anchors at two interior vertices of their own meshes."""
    alg, _ = mesh(source, target)
    meshes = [alg.GetOutput(k) for k in (0, 1)]
    triangles = vtk_to_numpy(meshes[0].GetPolys().GetConnectivityArray()).reshape(-1, 3)
    edges = {}
    for tri in triangles:
        for p, q in ((tri[0], tri[1]), (tri[1], tri[2]), (tri[2], tri[0])):
            key = (min(p, q), max(p, q))
            edges[key] = edges.get(key, 0) + 1
    boundary = {v for key, count in edges.items() if count == 1 for v in key}
    interior = [v for v in range(meshes[0].GetNumberOfPoints()) if v not in boundary]
    chosen = random.Random(seed).sample(interior, 2)
    places = [vtk_to_numpy(m.GetPoints().GetData())[chosen, :2] for m in meshes]
    return with_inner_anchors(source, places[0], 100), with_inner_anchors(target, places[1], 100)


def summarize_letter_pairs(inner_anchors=False, edge_fraction=0.0):
    """The summary over all ordered pairs of the sample letters; with edge_fraction, at a target
    edge length of that fraction of the source letter's height (no point budget there)."""
    letters = sorted(path.stem[-1] for path in DATA.glob("letter_?.vtp"))
    angles, over, failed, times, points = {}, [], [], {}, {}
    for a, b in itertools.permutations(letters, 2):
        source, target = letter(a), letter(b)
        budget = 2 * (source.GetNumberOfPoints() + target.GetNumberOfPoints())
        if inner_anchors:
            source, target = anchored_by_own_map(source, target, a + b)
        bounds = source.GetBounds()
        alg, times[a + b] = mesh(source, target, edge_fraction * (bounds[3] - bounds[2]))
        points[a + b] = alg.GetOutput(0).GetNumberOfPoints()
        if points[a + b] == 0:
            failed.append(a + b)
            continue
        angles[a + b] = smaller_minimum_angle(alg)
        if points[a + b] > budget:
            over.append(f"{a}->{b} {points[a + b]}/{budget}")
    worst = min(angles, key=angles.get)
    slowest = max(times, key=times.get)
    density = (f" at an edge of {100 * edge_fraction:g} % of the height" if edge_fraction
               else " with two inner anchors" if inner_anchors else "")
    sizes = (f"points median {statistics.median(points.values()):.0f}, at most {max(points.values())}"
             if edge_fraction else f"over the point budget: {', '.join(over) or 'none'}")
    print(f"\nall {len(times)} ordered letter pairs{density}: smaller minimum angle median {statistics.median(angles.values()):.1f}, "
          f"worst {angles[worst]:.1f} ({worst[0]} -> {worst[1]}), {sum(x >= 15.0 for x in angles.values())} pairs "
          f">= 15; {sizes}; failed: {', '.join(failed) or 'none'}; "
          f"{sum(times.values()):.1f} s in all, slowest {slowest[0]} -> {slowest[1]} {times[slowest]:.2f} s")


def fine_and_large_pairs():
    """Letter pairs at requested spacings finer than the automatic one, and pairs of outlines
    split to 5,000 points each at the automatic density."""
    for fraction in FINE_FRACTIONS:
        summarize_letter_pairs(edge_fraction=fraction)
    start_table()
    for a, b in FINEST_PAIRS:
        source, target = letter(a), letter(b)
        bounds = source.GetBounds()
        measure(f"{a} -> {b} {100 * FINEST_FRACTION:g} %", source, target,
                edge_length=FINEST_FRACTION * (bounds[3] - bounds[2]))
    for a, b in LARGE_PAIRS:
        measure(f"{a} -> {b} {LARGE_POINTS}", subdivided(letter(a), LARGE_POINTS),
                subdivided(letter(b), LARGE_POINTS))


if __name__ == "__main__":
    if "--threads" in sys.argv[1:]:
        THREADS = int(sys.argv[sys.argv.index("--threads") + 1])
    if "--stars" in sys.argv[1:]:
        STARS = int(sys.argv[sys.argv.index("--stars") + 1])
    if "--inner-anchors" in sys.argv[1:]:
        summarize_letter_pairs(inner_anchors=True)
    elif "--dense" in sys.argv[1:]:
        dense_pairs()
    elif "--fine" in sys.argv[1:]:
        fine_and_large_pairs()
    else:
        main()
