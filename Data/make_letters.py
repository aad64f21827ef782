#!/usr/bin/env python3
"""Writes capital-letter outlines from the DejaVu Sans font into this folder as .vtp files.

Each glyph comes from matplotlib's TextPath; quadratic and cubic Bezier pieces are sampled at
CURVE_SAMPLES points each, straight pieces keep their ends. Every closed contour becomes one
polygon cell (outer boundary and holes alike; the filters sort out which is which). Letters are
10 units tall. Run with Debian's /usr/bin/python3.
"""
import pathlib

import numpy as np
from matplotlib.font_manager import FontProperties
from matplotlib.path import Path
from matplotlib.textpath import TextPath
from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData
from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

LETTERS = "ABCDOPSZ"
CURVE_SAMPLES = 6
SIZE = 10.0


def contours(letter):
    path = TextPath((0, 0), letter, size=SIZE, prop=FontProperties(family="DejaVu Sans"))
    loops, current = [], []
    for segment, code in path.iter_bezier():
        if code == Path.MOVETO:
            if len(current) > 2:
                loops.append(current)
            current = [tuple(segment.control_points[0])]
            continue
        if code == Path.CLOSEPOLY:
            continue
        if code == Path.LINETO:
            current.append(tuple(segment.control_points[-1]))
        else:
            for t in np.linspace(0.0, 1.0, CURVE_SAMPLES + 1)[1:]:
                current.append(tuple(segment.point_at_t(t)))
    if len(current) > 2:
        loops.append(current)
    cleaned = []
    for loop in loops:
        points = [p for k, p in enumerate(loop) if k == 0 or np.hypot(p[0] - loop[k - 1][0], p[1] - loop[k - 1][1]) > 1e-9]
        if np.hypot(points[0][0] - points[-1][0], points[0][1] - points[-1][1]) <= 1e-9:
            points.pop()
        cleaned.append(points)
    return cleaned


def write(letter, path):
    points, polys = vtkPoints(), vtkCellArray()
    points.SetDataTypeToDouble()
    for loop in contours(letter):
        polys.InsertNextCell(len(loop))
        for x, y in loop:
            polys.InsertCellPoint(points.InsertNextPoint(x, y, 0.0))
    shape = vtkPolyData()
    shape.SetPoints(points)
    shape.SetPolys(polys)
    writer = vtkXMLPolyDataWriter()
    writer.SetFileName(str(path))
    writer.SetInputData(shape)
    writer.SetDataModeToAscii()
    writer.Write()


def main():
    here = pathlib.Path(__file__).resolve().parent
    for letter in LETTERS:
        write(letter, here / f"letter_{letter}.vtp")


if __name__ == "__main__":
    main()
