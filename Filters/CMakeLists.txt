add_subdirectory(Core)

vtk_module_add_module(StrainMorph::Filters
  CLASSES vtkIsomorphicMeshFilter vtkStrainInterpolationMorph
  SOURCES vtkStrainMorphConversion.cxx
  PRIVATE_HEADERS vtkStrainMorphConversion.h)
vtk_module_link(StrainMorph::Filters PRIVATE strainmorph_core)
