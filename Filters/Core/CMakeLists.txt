# The numerical core: plain C++ on Eigen, no VTK (checked by the strainmorph_core_is_vtk_free
# test). Built position-independent so the shared VTK module can link it in.
set(strainmorph_core_sources
  Assembly.cxx
  BlockCholesky.cxx
  BoundaryCorrespondence.cxx
  ConjugateGradient.cxx
  Slit.cxx
  ConstrainedTriangulation.cxx
  Dissection.cxx
  IsomorphicMesh.cxx
  MapRelaxation.cxx
  MeanValueEmbedding.cxx
  MeshPairOptimization.cxx
  Shape.cxx
  Energy.cxx
  Extrapolation.cxx
  Interpolation.cxx
  HelperThread.cxx
  Mesh.cxx
  MeshValidation.cxx
  OutlineLoops.cxx
  Morph.cxx
  NewtonSolver.cxx
  ReferenceGeometry.cxx
  SparseCholesky.cxx
  RigidMotion.cxx
  Strain.cxx)

find_package(CGAL 5 REQUIRED)
# CHOLMOD (SuiteSparse) for the supernodal factorization of large tangents; optional.
find_path(STRAINMORPH_CHOLMOD_INCLUDE_DIR cholmod.h PATH_SUFFIXES suitesparse)
find_library(STRAINMORPH_CHOLMOD_LIBRARY cholmod)

set(strainmorph_warnings -Wall -Wextra -Wpedantic -Werror)

function(strainmorph_add_core name)
  add_library(${name} STATIC ${strainmorph_core_sources})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${name} PUBLIC "${CMAKE_CURRENT_FUNCTION_LIST_DIR}")
  target_link_libraries(${name} PUBLIC Eigen3::Eigen PRIVATE CGAL::CGAL)
  target_compile_options(${name} PRIVATE ${strainmorph_warnings} ${ARGN})
  if(STRAINMORPH_CHOLMOD_INCLUDE_DIR AND STRAINMORPH_CHOLMOD_LIBRARY)
    target_compile_definitions(${name} PRIVATE STRAINMORPH_HAVE_CHOLMOD)
    target_include_directories(${name} SYSTEM PRIVATE "${STRAINMORPH_CHOLMOD_INCLUDE_DIR}")
    target_link_libraries(${name} PRIVATE "${STRAINMORPH_CHOLMOD_LIBRARY}")
  endif()
endfunction()

strainmorph_add_core(strainmorph_core)
if(BUILD_TESTING AND STRAINMORPH_SANITIZED_CORE_TESTS)
  strainmorph_add_core(strainmorph_core_sanitized -O1 -g ${strainmorph_sanitizer_flags})
  target_link_options(strainmorph_core_sanitized PUBLIC ${strainmorph_sanitizer_flags})
endif()
