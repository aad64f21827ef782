# Python tests of the wrapped filters, run by Debian's interpreter (it has ParaView's vtkmodules).
find_program(STRAINMORPH_PYTHON python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
foreach(test_file test_bar_properties test_isomorphic_filter test_morph_filter test_outlines test_package
    test_series_cli)
  add_test(NAME python_${test_file}
    COMMAND ${STRAINMORPH_PYTHON} -m pytest -q -p no:cacheprovider
      ${CMAKE_CURRENT_SOURCE_DIR}/${test_file}.py)
  set_tests_properties(python_${test_file} PROPERTIES
    ENVIRONMENT "PYTHONPATH=${STRAINMORPH_PYTHON_BUILD_DIR};STRAINMORPH_BUILD_DIR=${CMAKE_BINARY_DIR}")
endforeach()
