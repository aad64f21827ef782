"""StrainMorph: morph 2D shapes by strain-field interpolation (Yan, Hu & Martin).

The VTK filters are wrapped C++; this package re-exports them with a few helpers.
"""
import vtkmodules.vtkCommonExecutionModel  # noqa: F401  (the filters' base classes)

from .StrainMorphFilters import vtkStrainInterpolationMorph

__all__ = ["vtkStrainInterpolationMorph"]
