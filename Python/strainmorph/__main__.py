"""Command line: morph two meshes with identical connectivity and write the frames.

    python3 -m strainmorph SOURCE TARGET -o out/morph.pvd [options]
"""
from __future__ import annotations

import argparse
import sys
from typing import List, Optional

from vtkmodules.vtkCommonCore import vtkCommand, vtkIdList, vtkLogger, vtkOutputWindow, vtkStringOutputWindow
from vtkmodules.vtkCommonDataModel import VTK_PIXEL, VTK_POLYGON, VTK_QUAD, VTK_TRIANGLE, VTK_TRIANGLE_STRIP

from .curves import plot_strain_curves, strain_curves
from .progress import ProgressBar
from .render import PICTURE_ARRAYS, render_frames
from .series import (
    INTERPOLATIONS,
    METHODS,
    MorphError,
    is_isomorphic_pair,
    isomorphic_meshes,
    morph,
    read_mesh,
    time_steps,
    vtk_message_text,
    write_series,
)


AREA_CELL_TYPES = (VTK_TRIANGLE, VTK_QUAD, VTK_PIXEL, VTK_POLYGON, VTK_TRIANGLE_STRIP)


def _is_mesh(dataset) -> bool:
    """Whether dataset is a mesh of a shape (cells with an area that share points) rather than
    its outline (a polygon per loop)."""
    ids = vtkIdList()
    used = []
    for c in range(dataset.GetNumberOfCells()):
        if dataset.GetCellType(c) in AREA_CELL_TYPES:
            dataset.GetCellPoints(c, ids)
            used += {ids.GetId(k) for k in range(ids.GetNumberOfIds())}
    return len(set(used)) < len(used)


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="strainmorph",
        description="Morph a source mesh into a target mesh (same points, same cells) by "
        "strain-field interpolation and write the frames as a .pvd + .vtu series. Two outlines "
        "(polydata loops), or two meshes that differ, are first meshed with identical connectivity "
        "(a mesh by its boundary).",
    )
    parser.add_argument("source", help="source mesh or outline (.vtu, .vtp, .vtk; outlines also .csv or .svg)")
    parser.add_argument("target", help="target mesh with the same points and cells, or outline")
    parser.add_argument("--input", choices=["auto", "meshes", "outlines"], default="auto",
                        help="meshes: morph the inputs as they are; outlines: first mesh both shapes "
                        "with identical connectivity (the boundaries of meshes); auto (default): "
                        "meshes when both are triangle/quad meshes with the same points and cells, "
                        "else outlines")
    parser.add_argument("--edge-length", type=float, default=0.0,
                        help="interior point spacing when meshing outlines (default 0 = automatic)")
    parser.add_argument("--clean", type=float, default=0.0, metavar="FRACTION",
                        help="when meshing outlines, first merge each shape's points closer than "
                        "this fraction of its size (bounding-box diagonal), as ParaView's Clean does: "
                        "for outlines whose points crowd, such as contours of images, where a tenth "
                        "of a pixel is a good start (default 0 = keep every point)")
    parser.add_argument("-o", "--output", required=True, help="the .pvd file to write")
    parser.add_argument("--frames", type=int, default=31, help="frames including source and target (default 31)")
    parser.add_argument("--interpolation", choices=list(INTERPOLATIONS), default="principal-stretch",
                        help="strain interpolation in time (default principal-stretch: frame-invariant)")
    parser.add_argument("--method", choices=list(METHODS), default="strain-field",
                        help="strain-field (the paper) or linear-vertex (baseline)")
    parser.add_argument("--reference", type=int, nargs=2, metavar=("A", "B"), default=(-1, -1),
                        help="point ids of the translation and rotation references (-1 = automatic)")
    parser.add_argument("--tolerance", type=float, default=1e-6,
                        help="Newton tolerance (on the step, or on the error predicted after it) relative to the larger bounding-box diagonal of the two shapes (default 1e-6)")
    parser.add_argument("--threads", type=int,
                        help="threads that mesh outlines and solve the frames (0 = one per core; "
                        "default: outlines meshed on one per core, frames solved one after "
                        "another); meshes are the same whatever the threads; "
                        "frames: two on each factorization for meshes of 4,000 vertices or more "
                        "with fewer than 70 frames per thread (frames as sequentially, to "
                        "rounding), else in blocks of time steps (frames within the tolerance of "
                        "the sequential ones)")
    parser.add_argument("--png", metavar="DIR",
                        help="also draw every frame (cells coloured by --color-by, one colour range for "
                        "the whole sequence) and a contact sheet into DIR")
    parser.add_argument("--color-by", choices=list(PICTURE_ARRAYS), default="epsilon_x",
                        help="cell array the --png pictures show: a strain component, "
                        "strain_mismatch or area_ratio (default epsilon_x)")
    parser.add_argument("--plot", metavar="FILE",
                        help="also write the strain-versus-time curves of a few cells, strain-field "
                        "and linear-vertex side by side (the paper's Figure 3), as an image")
    parser.add_argument("--quiet", action="store_true", help="print nothing but errors")
    return parser


def main(argv: Optional[List[str]] = None) -> int:
    """Runs the command line on argv (default sys.argv[1:]); returns the exit code (0 = done,
    1 = the inputs cannot be read or morphed, 2 = invalid options)."""
    args = _parser().parse_args(argv)
    if not args.output.endswith(".pvd"):
        print(f"strainmorph: error: the output must be a .pvd file, not {args.output!r}", file=sys.stderr)
        return 2
    if args.threads is not None and args.threads < 0:
        print(f"strainmorph: error: --threads must be 0 (one per core) or more, not {args.threads}",
              file=sys.stderr)
        return 2
    mesh_threads = 0 if args.threads is None else args.threads
    frame_threads = _frame_threads(args)
    # Errors reach the user through MorphError and warnings through observers, not through
    # VTK's output window.
    vtkOutputWindow.SetInstance(vtkStringOutputWindow())
    vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)
    try:
        source = read_mesh(args.source)
        target = read_mesh(args.target)
        as_outlines = args.input == "outlines" or (
            args.input == "auto" and not is_isomorphic_pair(source, target))
        if as_outlines and args.input == "auto" and not args.quiet and all(
                _is_mesh(shape) for shape in (source, target)):
            print("the two meshes differ in their points or cells: meshing their outlines "
                  "(--input meshes refuses them instead)", flush=True)
        if as_outlines:
            mesh_bar = ProgressBar(100, "mesh ") if not args.quiet else None
            mesh_warnings: List[str] = []  # printed once the bar is done
            try:
                source, target = isomorphic_meshes(
                    source, target, edge_length=args.edge_length,
                    threads=mesh_threads, clean_tolerance=args.clean,
                    progress=(lambda f: mesh_bar.update(round(100 * f), "")) if mesh_bar else None,
                    warn=mesh_warnings.append)
            finally:
                if mesh_bar is not None:
                    mesh_bar.close()
            for text in mesh_warnings:
                print(f"strainmorph: warning: {text}", file=sys.stderr)
            if not args.quiet:
                print(f"meshed both outlines: {source.GetNumberOfPoints()} points, "
                      f"{source.GetNumberOfCells()} triangles", flush=True)
        alg = morph(source, target, frames=args.frames, interpolation=args.interpolation,
                    method=args.method, reference=args.reference, tolerance=args.tolerance,
                    threads=frame_threads)

        bar = ProgressBar(len(time_steps(alg)), "morph") if not args.quiet else None
        if bar is not None and frame_threads != 1:
            # In blocks of time steps, the first frame solved has all frames solved at once: the
            # bar follows that solve (every request also reports 0 and 1 around it, which would
            # make the bar jump). On two threads per factorization each request solves one
            # frame, reporting only 0 and 1.
            def follow_solve(caller, _event) -> None:
                if 0.0 < caller.GetProgress() < 1.0:
                    bar.update(round(caller.GetProgress() * bar.total), "solving the frames in blocks")

            alg.AddObserver(vtkCommand.ProgressEvent, follow_solve)
        # While the bar redraws its line, warnings wait until it is done.
        held_warnings: List[str] = []

        def warn(_caller, _event, message=None) -> None:
            text = f"strainmorph: warning: {vtk_message_text(str(message))}"
            if bar is not None and bar.enabled:
                held_warnings.append(text)
            else:
                print(text, file=sys.stderr)

        warn.CallDataType = 13  # VTK_STRING
        alg.AddObserver(vtkCommand.WarningEvent, warn)

        def report(k: int, count: int, t: float, frame) -> None:
            if bar is None:
                return
            fields = frame.GetFieldData()
            iterations = fields.GetArray("NewtonIterations").GetValue(0)
            residual = fields.GetArray("Residual").GetValue(0)
            if bar.enabled:
                bar.update(k + 1, f"t = {t:.3f}  Newton {iterations:3d}  W = {residual:.1e}")
                return
            note = "" if fields.GetArray("Converged").GetValue(0) else "  NOT CONVERGED"
            print(f"frame {k + 1:4d}/{count}  t = {t:.4f}  Newton iterations {iterations:3d}  "
                  f"residual W = {residual:.3e}{note}", flush=True)

        try:
            written = write_series(alg, args.output, progress=report)
        finally:
            if bar is not None:
                bar.close()
            for text in held_warnings:
                print(text, file=sys.stderr)
        if args.png:
            pictures = render_frames(alg, args.png, args.color_by)
            if not args.quiet:
                print(f"wrote {len(pictures) - 1} frame pictures and {pictures[-1]}")
        if args.plot:
            _plot(source, target, args)
    except MorphError as error:
        print(f"strainmorph: error: {error}", file=sys.stderr)
        return 1
    if not args.quiet:
        print(f"wrote {args.output} ({len(written)} frames)")
    return 0


def _frame_threads(args) -> int:
    """The threads that solve the frames: one unless --threads says otherwise. (Outlines are
    meshed on one thread per core unless it does: the meshes are the same on any number, while
    frames on several differ from sequential ones within the tolerance.)"""
    return 1 if args.threads is None else args.threads


def _plot(source, target, args) -> None:
    """The Figure 3 plot: the cells whose epsilon_x changes most, least and in between."""
    panels = {}
    for method in ("strain-field", "linear-vertex"):
        alg = morph(source, target, frames=args.frames, interpolation=args.interpolation,
                    method=method, reference=args.reference, tolerance=args.tolerance,
                    threads=_frame_threads(args))
        if not panels:
            final = strain_curves(alg, range(source.GetNumberOfCells()))["epsilon_x"][-1]
            order = final.argsort()
            cells = sorted({int(order[0]), int(order[len(order) // 2]), int(order[-1])})
        panels[method] = strain_curves(alg, cells)
    plot_strain_curves(panels, cells, args.plot)
    if not args.quiet:
        print(f"wrote {args.plot}")


if __name__ == "__main__":
    sys.exit(main())
