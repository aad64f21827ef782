"""Shared fixtures: the sample data and helpers to build meshes and capture VTK messages."""
import pathlib

import pytest
from vtkmodules.vtkCommonCore import vtkCommand, vtkLogger, vtkOutputWindow, vtkStringOutputWindow

DATA = pathlib.Path(__file__).resolve().parents[2] / "Data"

# Expected errors would otherwise flood the test log.
vtkOutputWindow.SetInstance(vtkStringOutputWindow())
vtkLogger.SetStderrVerbosity(vtkLogger.VERBOSITY_OFF)


@pytest.fixture
def data():
    return DATA


class Messages:
    """Collects the error and warning texts an algorithm reports."""

    def __init__(self, alg):
        self.errors, self.warnings = [], []
        for event, sink in ((vtkCommand.ErrorEvent, self.errors), (vtkCommand.WarningEvent, self.warnings)):
            def observer(_caller, _event, message=None, sink=sink):
                sink.append(str(message))

            observer.CallDataType = 13  # VTK_STRING
            alg.AddObserver(event, observer)


@pytest.fixture
def messages():
    return Messages
