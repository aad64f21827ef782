# Python tests of the wrapped filters, run by Debian's interpreter (it has ParaView's vtkmodules).
find_program(STRAINMORPH_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
foreach(test_file test_bar_properties test_isomorphic_filter test_morph_filter test_series_cli)
  add_test(NAME python_${test_file}
    COMMAND ${STRAINMORPH_PYTHON} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/${test_file}.py)
  set_tests_properties(python_${test_file} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/lib/python3/dist-packages")
endforeach()
