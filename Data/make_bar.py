#!/usr/bin/env python3
"""Writes the bent-bar sample pairs (the paper's Figure 2 case) into this folder.

A 1 x 8 bar (x in [0, 8], y in [-1/2, 1/2]) meshed with 16 x 2 cells, and its image bent into a
half ring whose centre line keeps length 8: a point (x, y) goes to polar angle pi x / 8 at radius
8 / pi - y. Written as triangles (each cell split, diagonals alternating) and as quadrilaterals.

Run with Debian's /usr/bin/python3 (it has ParaView's vtkmodules).
"""
import math
import pathlib

from vtkmodules.vtkCommonCore import vtkPoints
from vtkmodules.vtkCommonDataModel import VTK_QUAD, VTK_TRIANGLE, vtkUnstructuredGrid
from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridWriter

NX, NY, LENGTH, WIDTH = 16, 2, 8.0, 1.0


def grid_points():
    return [(LENGTH * i / NX, WIDTH * j / NY - WIDTH / 2) for j in range(NY + 1) for i in range(NX + 1)]


def bent(point):
    x, y = point
    angle = math.pi * x / LENGTH
    radius = LENGTH / math.pi - y
    return (radius * math.cos(angle), radius * math.sin(angle))


def cells(quads):
    def vid(i, j):
        return j * (NX + 1) + i

    for j in range(NY):
        for i in range(NX):
            a, b, c, d = vid(i, j), vid(i + 1, j), vid(i + 1, j + 1), vid(i, j + 1)
            if quads:
                yield VTK_QUAD, (a, b, c, d)
            elif (i + j) % 2 == 0:
                yield VTK_TRIANGLE, (a, b, c)
                yield VTK_TRIANGLE, (a, c, d)
            else:
                yield VTK_TRIANGLE, (a, b, d)
                yield VTK_TRIANGLE, (b, c, d)


def write(path, points, quads):
    grid = vtkUnstructuredGrid()
    vtk_points = vtkPoints()
    vtk_points.SetDataTypeToDouble()
    for x, y in points:
        vtk_points.InsertNextPoint(x, y, 0.0)
    grid.SetPoints(vtk_points)
    for cell_type, ids in cells(quads):
        grid.InsertNextCell(cell_type, len(ids), ids)
    writer = vtkXMLUnstructuredGridWriter()
    writer.SetFileName(str(path))
    writer.SetInputData(grid)
    writer.SetDataModeToAscii()
    writer.Write()


def main():
    here = pathlib.Path(__file__).resolve().parent
    source = grid_points()
    target = [bent(p) for p in source]
    for quads, name in ((False, "bar"), (True, "bar_quad")):
        write(here / f"{name}_source.vtu", source, quads)
        write(here / f"{name}_target.vtu", target, quads)


if __name__ == "__main__":
    main()
