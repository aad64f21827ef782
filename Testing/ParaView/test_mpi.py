"""Time-parallel morph under MPI pvbatch: the series equals a serial one to the Newton tolerance.

Usage: mpiexec -n 2 pvbatch --symmetric test_mpi.py DATA_DIR OUTPUT_DIR. Every process runs
this script; process 0 prints "mpi test passed" only when the checks of all processes passed.
"""
import pathlib
import sys
import traceback
import xml.etree.ElementTree as ElementTree

import numpy as np
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkIntArray
from vtkmodules.vtkParallelCore import vtkCommunicator, vtkMultiProcessController

from strainmorph import isomorphic_meshes, morph, read_mesh, write_series
from strainmorph.parallel import frame_blocks, write_series_parallel

data, output = pathlib.Path(sys.argv[1]), pathlib.Path(sys.argv[2])
controller = vtkMultiProcessController.GetGlobalController()
rank, size = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()


def cases():
    yield "bar", read_mesh(data / "bar_source.vtu"), read_mesh(data / "bar_target.vtu"), 31
    yield "letters_OD", *isomorphic_meshes(read_mesh(data / "letter_O.vtp"), read_mesh(data / "letter_D.vtp")), 21


def check():
    assert size >= 2, f"run with at least 2 MPI processes, not {size}"
    for name, source, target, frames in cases():
        series = output / f"{name}_parallel.pvd"
        alg = morph(source, target, frames=frames)
        written = write_series_parallel(alg, series)
        block = frame_blocks(frames, size)[rank]
        assert [int(p.stem.rsplit("_", 1)[1]) for p in written] == list(block)
        # This process solved only its own block: no frame before it.
        interior = [k for k in block if 0 < k < frames - 1]
        assert alg.GetNumberOfFrameSolves() == len(interior), (alg.GetNumberOfFrameSolves(), interior)
        controller.Barrier()
        if rank != 0:
            continue
        serial = morph(source, target, frames=frames)
        serial_files = write_series(serial, output / f"{name}_serial.pvd")
        entries = list(ElementTree.parse(series).getroot().iter("DataSet"))
        assert [float(e.get("timestep")) for e in entries] == [k / (frames - 1) for k in range(frames)]
        diagonal = np.linalg.norm(np.ptp(vtk_to_numpy(source.GetPoints().GetData()), axis=0))
        worst = 0.0
        for entry, serial_file in zip(entries, serial_files):
            parallel_frame, serial_frame = read_mesh(series.parent / entry.get("file")), read_mesh(serial_file)
            a = vtk_to_numpy(parallel_frame.GetPoints().GetData())
            b = vtk_to_numpy(serial_frame.GetPoints().GetData())
            worst = max(worst, float(np.abs(a - b).max()) / diagonal)
            for array in ("epsilon_x", "epsilon_y", "gamma_xy"):
                p = vtk_to_numpy(parallel_frame.GetCellData().GetArray(array))
                q = vtk_to_numpy(serial_frame.GetCellData().GetArray(array))
                assert np.abs(p - q).max() <= 1e-4, (name, entry.get("file"), array)
        # Both are minimizers to the Newton tolerance (1e-6 of the diagonal on the step).
        assert worst <= 1e-5, (name, worst)
        print(f"{name}: {frames} frames on {size} processes, largest difference from serial "
              f"{worst:.1e} of the diagonal", flush=True)


failure = 0
try:
    check()
except Exception:
    traceback.print_exc()
    failure = 1
flags, totals = vtkIntArray(), vtkIntArray()
flags.InsertNextValue(failure)
controller.AllReduce(flags, totals, vtkCommunicator.SUM_OP)
if rank == 0 and totals.GetValue(0) == 0:
    print("mpi test passed", flush=True)
if totals.GetValue(0):
    sys.exit(1)  # on success pvbatch returns normally, so that MPI finalizes
