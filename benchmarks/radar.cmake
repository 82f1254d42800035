# Radar front end: ego velocity per scan, Doppler factor per point.
if(TARGET fire_livwo::radar)
  fire_livwo_add_benchmark(bench_radar SOURCES bench_radar.cpp
                           LIBS fire_livwo::radar fire_livwo::factors)
endif()
