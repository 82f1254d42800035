# bench_sim: the simulator against real time on the `mine` scenario (run on one core:
# taskset -c 0 bench_sim). Included by benchmarks/CMakeLists.txt when present.
if(TARGET fire_livwo::sim)
  fire_livwo_add_benchmark(bench_sim SOURCES bench_sim.cpp LIBS fire_livwo::sim)
endif()
