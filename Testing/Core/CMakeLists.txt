find_package(Catch2 2 REQUIRED)

# Catch2's main is compiled once and linked into both the plain and the sanitized runs.
add_library(strainmorph_catch_main OBJECT CatchMain.cxx)
target_link_libraries(strainmorph_catch_main PUBLIC Catch2::Catch2)

set(strainmorph_core_test_sources
  TestEnergy.cxx
  TestExtrapolation.cxx
  TestHelperThread.cxx
  TestIsomorphicMesh.cxx
  TestMapRelaxation.cxx
  TestMeshes.cxx
  TestMorph.cxx
  TestNewton.cxx
  TestOutlineLoops.cxx
  TestShapes.cxx
  TestSparseCholesky.cxx
  TestStrain.cxx
  TestValidation.cxx)

# cases: the Catch2 test spec to run; the rest are compile options.
function(strainmorph_add_core_tests name core cases)
  add_executable(${name} ${strainmorph_core_test_sources} $<TARGET_OBJECTS:strainmorph_catch_main>)
  target_link_libraries(${name} PRIVATE ${core} Catch2::Catch2)
  target_compile_options(${name} PRIVATE ${ARGN})
  add_test(NAME ${name} COMMAND ${name} --order rand --rng-seed 1 ${cases})
endfunction()

strainmorph_add_core_tests(strainmorph_core_tests strainmorph_core "*")
if(STRAINMORPH_SANITIZED_CORE_TESTS)
  # Cases tagged [slow] (minutes under the sanitizers, a second without) run in the plain build only.
  strainmorph_add_core_tests(strainmorph_core_tests_sanitized strainmorph_core_sanitized "~[slow]"
    -O1 -g ${strainmorph_sanitizer_flags})
  set_tests_properties(strainmorph_core_tests_sanitized PROPERTIES
    ENVIRONMENT "ASAN_OPTIONS=detect_leaks=1:abort_on_error=1;UBSAN_OPTIONS=print_stacktrace=1")
endif()

# The core must stay VTK-free: no header of it may include a VTK header.
add_test(NAME strainmorph_core_is_vtk_free
  COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${PROJECT_SOURCE_DIR}/Filters/Core
    -P ${CMAKE_CURRENT_SOURCE_DIR}/CheckVtkFree.cmake)
