"""Reading meshes, running a morph, and writing its frames as a .pvd + .vtu series."""
from __future__ import annotations

import os
import pathlib
from typing import Callable, Iterable, List, Optional, Sequence, Tuple
from xml.sax.saxutils import quoteattr

from vtkmodules.vtkCommonCore import vtkCommand
from vtkmodules.vtkCommonDataModel import vtkPointSet, vtkPolyData
from vtkmodules.vtkCommonExecutionModel import vtkAlgorithm, vtkStreamingDemandDrivenPipeline
from vtkmodules.vtkFiltersCore import vtkCleanPolyData
from vtkmodules.vtkFiltersGeometry import vtkGeometryFilter
from vtkmodules.vtkIOLegacy import vtkDataSetReader
from vtkmodules.vtkIOXML import (
    vtkXMLPolyDataReader,
    vtkXMLUnstructuredGridReader,
    vtkXMLUnstructuredGridWriter,
)

from .outlines import OutlineError, read_csv_outline, read_svg_outline
from .StrainMorphFilters import vtkIsomorphicMeshFilter, vtkStrainInterpolationMorph

#: Names accepted for ``interpolation`` and the filter's mode for each.
INTERPOLATIONS = {
    "linear": vtkStrainInterpolationMorph.LINEAR,
    "modified": vtkStrainInterpolationMorph.MODIFIED,
    "principal-stretch": vtkStrainInterpolationMorph.PRINCIPAL_STRETCH,
}

#: Names accepted for ``method`` and the filter's method for each.
METHODS = {
    "strain-field": vtkStrainInterpolationMorph.STRAIN_FIELD,
    "linear-vertex": vtkStrainInterpolationMorph.LINEAR_VERTEX,
}


class MorphError(RuntimeError):
    """A mesh could not be read or a morph could not be built; the message says why."""


def read_mesh(path: os.PathLike | str) -> vtkPointSet:
    """Reads a mesh or a shape outline from a file.

    ``.vtu``, ``.vtp`` and legacy ``.vtk`` files are read by VTK; ``.csv`` (x,y per loop) and
    ``.svg`` (paths and basic shapes) outlines by :mod:`strainmorph.outlines`, as polydata loops.
    Raises MorphError when the file is missing, of another format, malformed, or holds no points.
    """
    path = pathlib.Path(path)
    if not path.is_file():
        raise MorphError(f"cannot read {path}: no such file")
    outline_readers = {".csv": read_csv_outline, ".svg": read_svg_outline}
    if path.suffix.lower() in outline_readers:
        try:
            return outline_readers[path.suffix.lower()](path)
        except (OutlineError, UnicodeDecodeError) as error:
            raise MorphError(f"cannot read {path}: {error}") from None
    readers = {".vtu": vtkXMLUnstructuredGridReader, ".vtp": vtkXMLPolyDataReader, ".vtk": vtkDataSetReader}
    reader_type = readers.get(path.suffix.lower())
    if reader_type is None:
        raise MorphError(f"cannot read {path}: unknown format {path.suffix!r} "
                         "(use .vtu, .vtp, .vtk, .csv or .svg)")
    reader = reader_type()
    errors = _collect_messages(reader)
    reader.SetFileName(str(path))
    reader.Update()
    data = reader.GetOutputDataObject(0)
    if errors or not isinstance(data, vtkPointSet) or data.GetNumberOfPoints() == 0:
        detail = errors[0] if errors else "it holds no points"
        raise MorphError(f"cannot read {path}: {detail}")
    mesh = data.NewInstance()
    mesh.ShallowCopy(data)
    return mesh


def is_isomorphic_pair(source: vtkPointSet, target: vtkPointSet) -> bool:
    """Whether two datasets are meshes of triangles/quads with the same points and cells."""
    if source.GetNumberOfPoints() != target.GetNumberOfPoints() or source.GetNumberOfCells() != target.GetNumberOfCells():
        return False
    if source.GetNumberOfCells() == 0:
        return False
    for c in range(source.GetNumberOfCells()):
        a, b = source.GetCell(c), target.GetCell(c)
        if a.GetNumberOfPoints() not in (3, 4) or a.GetCellType() != b.GetCellType():
            return False
        if [a.GetPointId(k) for k in range(a.GetNumberOfPoints())] != [b.GetPointId(k) for k in range(b.GetNumberOfPoints())]:
            return False
    return True


def _cleaned(shape: vtkPointSet, tolerance: float) -> vtkPolyData:
    """shape as polydata with its points closer than tolerance (a fraction of its bounding box's
    diagonal) merged, and the cells that collapse dropped."""
    if not shape.IsA("vtkPolyData"):
        surface = vtkGeometryFilter()
        surface.SetInputData(shape)
        surface.Update()
        shape = surface.GetOutput()
    clean = vtkCleanPolyData()
    clean.SetInputData(shape)
    clean.SetTolerance(tolerance)
    clean.ConvertLinesToPointsOff()
    clean.ConvertPolysToLinesOff()
    clean.Update()
    return clean.GetOutput()


def isomorphic_meshes(
    source: vtkPointSet,
    target: vtkPointSet,
    *,
    edge_length: float = 0.0,
    merge_threshold: float = 0.5,
    optimize: bool = True,
    threads: int = 0,
    clean_tolerance: float = 0.0,
    progress: Optional[Callable[[float], None]] = None,
    warn: Optional[Callable[[str], None]] = None,
) -> Tuple[vtkPolyData, vtkPolyData]:
    """Meshes two shapes with identical connectivity: outlines (polydata loops), or meshes of
    the shapes (polydata or unstructured grids of polygons), whose boundaries are the outlines.

    ``edge_length``, ``merge_threshold``, ``optimize`` and ``threads`` are the filter's options
    (0 = automatic density; threads default to 0 = one per core, the meshes the same whatever
    the threads); ``clean_tolerance`` > 0 first merges each shape's points closer than that
    fraction of its bounding box's diagonal (``vtkCleanPolyData``, as ParaView's Clean: each
    point kept is an input point), for outlines whose points crowd, such as contours of images
    (a tenth of a pixel is a good start); 0 keeps every point.
    ``progress(fraction)`` is called as the meshing advances, and ``warn(text)`` once
    for each warning of the filter when it is done (such as meshes over the point budget; without
    ``warn`` they go to VTK's output window). Returns the (source mesh, target mesh) pair of
    vtkPolyData; raises MorphError with the filter's message when the shapes cannot be meshed.
    """
    if threads < 0:
        raise MorphError(f"threads must be 0 (one per core) or more, not {threads}")
    if not 0.0 <= clean_tolerance < 1.0:
        raise MorphError(f"the clean tolerance must be in [0, 1) (a fraction of the shape's size), "
                         f"not {clean_tolerance}")
    for name, shape in (("source", source), ("target", target)):
        if not shape.IsA("vtkPointSet"):
            raise MorphError(f"the {name} shape must be polydata or an unstructured grid (its "
                             f"loops, or a mesh of it), not a {shape.GetClassName()}")
    if clean_tolerance > 0.0:
        source, target = _cleaned(source, clean_tolerance), _cleaned(target, clean_tolerance)
    alg = vtkIsomorphicMeshFilter()
    errors = _collect_messages(alg)
    warnings = _collect_messages(alg, vtkCommand.WarningEvent) if warn else []
    alg.SetInputData(0, source)
    alg.SetInputData(1, target)
    alg.SetTargetEdgeLength(edge_length)
    alg.SetMergeThreshold(merge_threshold)
    alg.SetOptimize(optimize)
    alg.SetNumberOfThreads(threads)
    if progress:
        alg.AddObserver(vtkCommand.ProgressEvent, lambda caller, _event: progress(caller.GetProgress()))
    alg.Update()
    if errors or alg.GetOutput(0).GetNumberOfPoints() == 0:
        raise MorphError(errors[0] if errors else "the shapes could not be meshed")
    for text in warnings:
        warn(text)
    meshes = []
    for port in (0, 1):
        mesh = alg.GetOutput(port).NewInstance()
        mesh.ShallowCopy(alg.GetOutput(port))
        meshes.append(mesh)
    return meshes[0], meshes[1]


def morph(
    source: vtkPointSet,
    target: vtkPointSet,
    *,
    frames: int = 31,
    interpolation: str = "principal-stretch",
    method: str = "strain-field",
    reference: Sequence[int] = (-1, -1),
    tolerance: float = 1e-6,
    max_iterations: int = 3000,
    continuation_steps: int = 1,
    threads: int = 1,
) -> vtkStrainInterpolationMorph:
    """Returns a vtkStrainInterpolationMorph of source into target, set up but not yet run.

    ``interpolation`` is one of INTERPOLATIONS, ``method`` one of METHODS; ``reference`` holds
    the point ids of A and B (-1 = automatic). ``threads`` solve the frames in blocks of time
    steps (0 = one per core; see the filter's NumberOfThreads): more than 1 gives frames within
    the tolerance of the sequential ones. Raises MorphError for an unknown name or a negative
    thread count.
    """
    if threads < 0:
        raise MorphError(f"threads must be 0 (one per core) or more, not {threads}")
    if interpolation not in INTERPOLATIONS:
        raise MorphError(f"unknown interpolation {interpolation!r}: choose one of {', '.join(INTERPOLATIONS)}")
    if method not in METHODS:
        raise MorphError(f"unknown method {method!r}: choose one of {', '.join(METHODS)}")
    alg = vtkStrainInterpolationMorph()
    alg.SetInputData(0, source)
    alg.SetInputData(1, target)
    alg.SetNumberOfTimeSteps(frames)
    alg.SetInterpolation(INTERPOLATIONS[interpolation])
    alg.SetMethod(METHODS[method])
    alg.SetReferencePointIds(*reference)
    alg.SetTolerance(tolerance)
    alg.SetMaximumNumberOfIterations(max_iterations)
    alg.SetContinuationSteps(continuation_steps)
    alg.SetNumberOfThreads(threads)
    return alg


def time_steps(alg: vtkAlgorithm, port: int = 0) -> List[float]:
    """The TIME_STEPS an algorithm publishes on an output port (after updating its information)."""
    alg.UpdateInformation()
    info = alg.GetOutputInformation(port)
    key = vtkStreamingDemandDrivenPipeline.TIME_STEPS()
    return list(info.Get(key)) if info.Has(key) else []


def write_series(
    alg: vtkAlgorithm,
    path: os.PathLike | str,
    progress: Optional[Callable[[int, int, float, vtkPointSet], None]] = None,
) -> List[pathlib.Path]:
    """Writes every time step of alg's output as ``.vtu`` files and a ``.pvd`` collection.

    Frames go to ``<stem>_<k>.vtu`` beside ``path``; ``progress(k, count, t, frame)`` is called
    after each frame. Raises MorphError with the filter's own message when a frame fails.
    Returns the paths of the frame files.
    """
    path = pathlib.Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    errors = _collect_messages(alg)
    times = time_steps(alg)
    if errors:
        raise MorphError(errors[0])
    written = []
    for k, t in enumerate(times):
        frame = write_frame(alg, path, k, t, errors)
        written.append(frame_path(path, k))
        if progress:
            progress(k, len(times), t, frame)
    write_pvd(path, times)
    return written


def frame_path(path: os.PathLike | str, step: int) -> pathlib.Path:
    """The ``.vtu`` file of time step ``step`` in the series ``path`` (``<stem>_<step>.vtu``)."""
    path = pathlib.Path(path)
    return path.with_name(f"{path.stem}_{step:04d}.vtu")


def write_frame(alg: vtkAlgorithm, path: os.PathLike | str, step: int, t: float,
                errors: Optional[List[str]] = None) -> vtkPointSet:
    """Updates alg at time t and writes that frame as step ``step`` of the series ``path``.

    ``errors`` is a list collecting alg's error messages (see write_series). Returns the frame;
    raises MorphError when the update or the write fails.
    """
    errors = errors if errors is not None else _collect_messages(alg)
    if not alg.UpdateTimeStep(t) or errors:
        raise MorphError(errors[0] if errors else f"the morph failed at t = {t}")
    frame = alg.GetOutputDataObject(0)
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetFileName(str(frame_path(path, step)))
    writer.SetInputData(frame)
    if not writer.Write():
        raise MorphError(f"cannot write {frame_path(path, step)}")
    return frame


def write_pvd(path: os.PathLike | str, times: Sequence[float]) -> None:
    """Writes the ``.pvd`` collection of the series ``path``: step k at times[k] (see frame_path)."""
    path = pathlib.Path(path)
    lines = ['<?xml version="1.0"?>', '<VTKFile type="Collection" version="0.1">', "  <Collection>"]
    for k, t in enumerate(times):
        lines.append(f'    <DataSet timestep="{t!r}" part="0" file={quoteattr(frame_path(path, k).name)}/>')
    lines += ["  </Collection>", "</VTKFile>", ""]
    path.write_text("\n".join(lines))


def _collect_messages(obj, event: int = vtkCommand.ErrorEvent) -> List[str]:
    """Starts collecting the messages obj reports with event (its errors by default); returns
    the (live) list. For an algorithm's errors, its executive's are collected too, after the
    algorithm's own, each as its first line (its report that the algorithm failed would print
    a dump of the pipeline request)."""
    messages: List[str] = []

    def on_message(_caller, _event, message=None):
        messages.append(vtk_message_text(str(message)))

    on_message.CallDataType = 13  # VTK_STRING: deliver the message text
    obj.AddObserver(event, on_message)
    if event == vtkCommand.ErrorEvent and obj.IsA("vtkAlgorithm"):
        def on_pipeline_error(_caller, _event, message=None):
            lines = [line for line in str(message).splitlines() if "): " in line]
            messages.append(lines[0].split("): ", 1)[1] if lines else str(message).strip())

        on_pipeline_error.CallDataType = 13
        obj.GetExecutive().AddObserver(vtkCommand.ErrorEvent, on_pipeline_error)
    return messages


def vtk_message_text(message: str) -> str:
    """The text of a VTK error or warning message, without its file, line and object prefix."""
    last = message.strip().splitlines()[-1] if message.strip() else message
    return last.split("): ", 1)[1] if "): " in last else last
