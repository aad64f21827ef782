# The plugin in ParaView's own Python front ends (no X server needed to load and update).
find_program(STRAINMORPH_PVPYTHON pvpython PATHS /usr/bin REQUIRED)
find_program(STRAINMORPH_PVBATCH pvbatch PATHS /usr/bin REQUIRED)
set(strainmorph_plugin_file
  "${CMAKE_BINARY_DIR}/lib/paraview-5.11/plugins/StrainMorphPlugin/StrainMorphPlugin.so")
foreach(front pvpython pvbatch)
  string(TOUPPER "${front}" front_upper)
  set(output "${CMAKE_CURRENT_BINARY_DIR}/${front}")
  file(MAKE_DIRECTORY "${output}")
  add_test(NAME paraview_plugin_${front}
    COMMAND ${STRAINMORPH_${front_upper}} ${CMAKE_CURRENT_SOURCE_DIR}/test_plugin.py
      ${strainmorph_plugin_file} ${PROJECT_SOURCE_DIR}/Data ${output})
  set_tests_properties(paraview_plugin_${front} PROPERTIES
    PASS_REGULAR_EXPRESSION "plugin test passed")
endforeach()

# The GUI itself under Xvfb: applies both filters and compares a screenshot with the baseline.
find_program(STRAINMORPH_XVFB_RUN xvfb-run REQUIRED)
find_program(STRAINMORPH_PARAVIEW paraview PATHS /usr/bin REQUIRED)
find_program(STRAINMORPH_GUI_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
add_test(NAME paraview_gui
  COMMAND ${STRAINMORPH_GUI_PYTHON} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test_gui.py)
set_tests_properties(paraview_gui PROPERTIES
  ENVIRONMENT "STRAINMORPH_PLUGIN=${strainmorph_plugin_file}"
  TIMEOUT 300)

# A time-parallel morph on 2 MPI processes of pvbatch equals the serial series.
find_program(STRAINMORPH_MPIEXEC mpiexec REQUIRED)
set(output "${CMAKE_CURRENT_BINARY_DIR}/mpi")
file(MAKE_DIRECTORY "${output}")
add_test(NAME paraview_mpi_time_parallel
  COMMAND ${STRAINMORPH_MPIEXEC} --allow-run-as-root --oversubscribe -n 2
    ${STRAINMORPH_PVBATCH} --symmetric ${CMAKE_CURRENT_SOURCE_DIR}/test_mpi.py
    ${PROJECT_SOURCE_DIR}/Data ${output})
set_tests_properties(paraview_mpi_time_parallel PROPERTIES
  ENVIRONMENT "PYTHONPATH=${STRAINMORPH_PYTHON_BUILD_DIR}"
  PASS_REGULAR_EXPRESSION "mpi test passed"
  TIMEOUT 300)
