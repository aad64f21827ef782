cmake_minimum_required(VERSION 3.20)
project(StrainMorph VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(STRAINMORPH_CORE_ONLY "Build only the VTK-free numerical core and its tests" OFF)
option(STRAINMORPH_SANITIZED_CORE_TESTS
  "Also build and test the core under AddressSanitizer + UndefinedBehaviorSanitizer" ON)
option(BUILD_TESTING "Build the tests" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
set(strainmorph_sanitizer_flags
  -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
include(GNUInstallDirs)
if(BUILD_TESTING)
  enable_testing()
endif()

if(STRAINMORPH_CORE_ONLY)
  add_subdirectory(Filters/Core)
else()
  find_package(ParaView 5.11 REQUIRED COMPONENTS RemotingCore RemotingServerManager)
  set(BUILD_SHARED_LIBS ON)
  # Python modules go where Debian's python3, pvpython and pvbatch look for them without any
  # PYTHONPATH: <prefix>/lib/python3/dist-packages for the distribution prefix /usr, else
  # <prefix>/lib/python3.X/dist-packages (Debian's site directory for /usr/local).
  find_package(Python3 3.9 REQUIRED COMPONENTS Interpreter)
  if(CMAKE_INSTALL_PREFIX STREQUAL "/usr")
    set(STRAINMORPH_PYTHON_DESTINATION "lib/python3/dist-packages")
  else()
    set(STRAINMORPH_PYTHON_DESTINATION
      "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages")
  endif()
  set(STRAINMORPH_PYTHON_BUILD_DIR "${CMAKE_BINARY_DIR}/${STRAINMORPH_PYTHON_DESTINATION}")
  set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
  set(CMAKE_LIBRARY_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_LIBDIR}")
  set(CMAKE_RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/${CMAKE_INSTALL_BINDIR}")

  vtk_module_scan(
    MODULE_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Filters/vtk.module"
    REQUEST_MODULES StrainMorph::Filters
    PROVIDES_MODULES strainmorph_modules
    ENABLE_TESTS OFF)
  vtk_module_build(
    MODULES ${strainmorph_modules}
    INSTALL_EXPORT StrainMorph
    HEADERS_DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/strainmorph")
  vtk_module_wrap_python(
    MODULES ${strainmorph_modules}
    TARGET StrainMorph::Python
    PYTHON_PACKAGE strainmorph
    MODULE_DESTINATION "${STRAINMORPH_PYTHON_DESTINATION}"
    LIBRARY_DESTINATION "${CMAKE_INSTALL_LIBDIR}"
    BUILD_STATIC OFF
    INSTALL_HEADERS OFF)
  add_subdirectory(Python)

  paraview_plugin_scan(
    PLUGIN_FILES "${CMAKE_CURRENT_SOURCE_DIR}/Plugin/paraview.plugin"
    PROVIDES_PLUGINS strainmorph_plugins
    ENABLE_BY_DEFAULT ON
    HIDE_PLUGINS_FROM_CACHE ON)
  paraview_plugin_build(
    PLUGINS ${strainmorph_plugins}
    LIBRARY_SUBDIRECTORY "paraview-5.11/plugins"
    AUTOLOAD ${strainmorph_plugins})
endif()

if(BUILD_TESTING)
  add_subdirectory(Testing)
endif()
add_subdirectory(bench)
