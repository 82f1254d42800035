# fusion: one LIO frame on a simulated Livox-like scan (needs the simulator for its data).
if(TARGET fire_livwo::fusion AND TARGET fire_livwo::sim)
  fire_livwo_add_benchmark(bench_lio SOURCES bench_lio.cpp LIBS fire_livwo::fusion fire_livwo::sim)
endif()
