add_subdirectory(Core)
if(NOT STRAINMORPH_CORE_ONLY)
  add_subdirectory(Python)
endif()
