find_package(benchmark REQUIRED)

# fire_livwo_add_benchmark(<name> SOURCES ... [LIBS ...])
function(fire_livwo_add_benchmark name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} benchmark::benchmark)
  fire_livwo_target_defaults(${name})
endfunction()

fire_livwo_add_benchmark(bench_ieskf SOURCES bench_ieskf.cpp LIBS fire_livwo::core fire_livwo::factors)

# Benchmarks of the other modules: benchmarks/<module>.cmake, included when present.
foreach(module IN ITEMS radar map vision detect registration sim io eval fusion)
  if(NOT module IN_LIST FIRE_LIVWO_DISABLE_MODULES)
    include("${CMAKE_CURRENT_SOURCE_DIR}/${module}.cmake" OPTIONAL)
  endif()
endforeach()
