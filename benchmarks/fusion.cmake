# fusion: one LIO frame on a simulated Livox-like scan (needs the simulator for its data).
if(TARGET fire_livwo::fusion AND TARGET fire_livwo::sim)
  fire_livwo_add_benchmark(bench_lio SOURCES bench_lio.cpp LIBS fire_livwo::fusion fire_livwo::sim)
endif()
# fusion: the velocity-stage channels (Doppler, wheel) per frame against the bare update.
if(TARGET fire_livwo::fusion)
  fire_livwo_add_benchmark(bench_channels SOURCES bench_channels.cpp LIBS fire_livwo::fusion)
endif()
