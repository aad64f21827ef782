# Benchmarks: programs that print figures (never tests).
add_executable(strainmorph_morph_bench morph_bench.cxx)
target_link_libraries(strainmorph_morph_bench PRIVATE strainmorph_core)
