# Puts the pure-Python part of the strainmorph package beside the wrapped module, in the build
# tree and in the install tree.
set(strainmorph_python_files
  __init__.py
  __main__.py
  curves.py
  render.py
  series.py)
set(strainmorph_package_dir "${CMAKE_BINARY_DIR}/lib/python3/dist-packages/strainmorph")
set(strainmorph_python_outputs)
foreach(file IN LISTS strainmorph_python_files)
  add_custom_command(
    OUTPUT "${strainmorph_package_dir}/${file}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
      "${CMAKE_CURRENT_SOURCE_DIR}/strainmorph/${file}" "${strainmorph_package_dir}/${file}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/strainmorph/${file}")
  list(APPEND strainmorph_python_outputs "${strainmorph_package_dir}/${file}")
  install(FILES "strainmorph/${file}" DESTINATION "lib/python3/dist-packages/strainmorph")
endforeach()
add_custom_target(strainmorph_python ALL DEPENDS ${strainmorph_python_outputs})
