# Puts the pure-Python part of the strainmorph package beside the wrapped module, in the build
# tree and in the install tree, and makes the `strainmorph` command for both.
set(strainmorph_python_files
  __init__.py
  __main__.py
  curves.py
  outlines.py
  parallel.py
  progress.py
  render.py
  series.py)
set(strainmorph_package_dir "${STRAINMORPH_PYTHON_BUILD_DIR}/strainmorph")
set(strainmorph_python_outputs)
foreach(file IN LISTS strainmorph_python_files)
  add_custom_command(
    OUTPUT "${strainmorph_package_dir}/${file}"
    COMMAND ${CMAKE_COMMAND} -E copy_if_different
      "${CMAKE_CURRENT_SOURCE_DIR}/strainmorph/${file}" "${strainmorph_package_dir}/${file}"
    DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/strainmorph/${file}")
  list(APPEND strainmorph_python_outputs "${strainmorph_package_dir}/${file}")
  install(FILES "strainmorph/${file}" DESTINATION "${STRAINMORPH_PYTHON_DESTINATION}/strainmorph")
endforeach()
add_custom_target(strainmorph_python ALL DEPENDS ${strainmorph_python_outputs})

# The interpreter that has ParaView's vtkmodules (Debian's own, not whichever python3 is on PATH).
set(STRAINMORPH_LAUNCHER_PYTHON "${Python3_EXECUTABLE}")
# Build tree: the command finds the package it was built with.
set(STRAINMORPH_LAUNCHER_PATH_LINE "sys.path.insert(0, \"${STRAINMORPH_PYTHON_BUILD_DIR}\")")
configure_file(launcher.py.in "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}/strainmorph"
  FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE WORLD_READ WORLD_EXECUTE
  @ONLY)
# Install tree: the package is in a directory Python searches by itself.
set(STRAINMORPH_LAUNCHER_PATH_LINE "")
configure_file(launcher.py.in "${CMAKE_CURRENT_BINARY_DIR}/strainmorph-installed" @ONLY)
install(PROGRAMS "${CMAKE_CURRENT_BINARY_DIR}/strainmorph-installed"
  DESTINATION "${CMAKE_INSTALL_BINDIR}" RENAME strainmorph)
