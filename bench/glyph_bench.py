#!/usr/bin/env python3
"""Meshing and morphing of glyphs that are not among the sample letters (prints figures; not a
test): how the tool does on shapes it was not developed on.

Random pairs of characters from DejaVu Serif, DejaVu Sans Mono and DejaVu Sans (lower case,
digits, capitals the samples lack, '&' and '@'), drawn with a fixed seed. For each pair: the
loops and boundary points of each glyph, the mesh points against the budget of
2 x (source + target boundary points), the smaller minimum angle, the meshing time, then the
morph of 31 frames: its time and the frames left unconverged. Pairs a glyph of which has an
island inside a hole (no single outer loop) are reported as refused. A summary ends the run.
Usage: glyph_bench.py [pairs, default 16] [seed, default 1].
Run with /usr/bin/python3 and the build's package on PYTHONPATH.
"""
import random
import statistics
import sys
import time

from vtkmodules.vtkCommonCore import vtkCommand

from strainmorph import MorphError, glyph_polydata, isomorphic_meshes, morph

CHARACTERS = "abdegopqsuyz0123456789&@EFGHKMNQRW"
FAMILIES = ["DejaVu Serif", "DejaVu Sans Mono", "DejaVu Sans"]
FRAMES = 31


def main():
    count = int(sys.argv[1]) if len(sys.argv) > 1 else 16
    rng = random.Random(int(sys.argv[2]) if len(sys.argv) > 2 else 1)
    glyphs = [(c, f) for c in CHARACTERS for f in FAMILIES]
    print(f"{'pair':34} {'loops':>5} {'bdry':>8} {'points':>6} {'budget':>6} {'angle':>5} "
          f"{'mesh_s':>6} {'morph_s':>7} {'unconv':>6}")
    rows, refused = [], 0
    for _ in range(count):
        (a, fa), (b, fb) = rng.sample(glyphs, 2)
        source, target = glyph_polydata(a, fa), glyph_polydata(b, fb)
        name = f"{a} {fa.replace('DejaVu ', '')} -> {b} {fb.replace('DejaVu ', '')}"
        loops = f"{source.GetNumberOfCells()},{target.GetNumberOfCells()}"
        boundary = f"{source.GetNumberOfPoints()},{target.GetNumberOfPoints()}"
        start = time.perf_counter()
        try:
            source_mesh, target_mesh = isomorphic_meshes(source, target)
        except MorphError as error:
            refused += 1
            print(f"{name:34} {loops:>5} {boundary:>8} refused: {error}")
            continue
        mesh_time = time.perf_counter() - start
        angle = min(mesh.GetFieldData().GetArray("MinimumAngle").GetTuple1(0)
                    for mesh in (source_mesh, target_mesh))
        points = source_mesh.GetNumberOfPoints()
        budget = 2 * (source.GetNumberOfPoints() + target.GetNumberOfPoints())
        alg = morph(source_mesh, target_mesh, frames=FRAMES)
        alg.AddObserver(vtkCommand.WarningEvent, lambda *_: None)  # counted below instead
        start = time.perf_counter()
        unconverged = 0
        for k in range(FRAMES):
            alg.UpdateTimeStep(k / (FRAMES - 1))
            unconverged += alg.GetOutput().GetFieldData().GetArray("Converged").GetTuple1(0) == 0
        morph_time = time.perf_counter() - start
        rows.append((points / budget, angle, mesh_time, morph_time, unconverged))
        print(f"{name:34} {loops:>5} {boundary:>8} {points:6d} {budget:6d} {angle:5.1f} "
              f"{mesh_time:6.2f} {morph_time:7.1f} {unconverged:6d}", flush=True)
    if rows:
        ratios, angles, mesh_times, morph_times, unconverged = zip(*rows)
        print(f"summary over {len(rows)} meshed pairs ({refused} refused): over the budget "
              f"{sum(r > 1.0 for r in ratios)} (worst {max(ratios):.1f}x), smaller minimum angle "
              f"median {statistics.median(angles):.1f} worst {min(angles):.1f} deg, meshing at most "
              f"{max(mesh_times):.2f} s, morphs median {statistics.median(morph_times):.1f} s "
              f"at most {max(morph_times):.1f} s, unconverged frames {sum(unconverged)} "
              f"in {sum(u > 0 for u in unconverged)} pairs")


if __name__ == "__main__":
    main()
