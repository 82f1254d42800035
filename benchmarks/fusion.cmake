# fusion: one LIO frame on a simulated Livox-like scan (needs the simulator for its data).
if(TARGET fire_livwo::fusion AND TARGET fire_livwo::sim)
  fire_livwo_add_benchmark(bench_lio SOURCES bench_lio.cpp LIBS fire_livwo::fusion fire_livwo::sim)
endif()
# fusion: the velocity-stage channels (Doppler, wheel) per frame against the bare update.
if(TARGET fire_livwo::fusion)
  fire_livwo_add_benchmark(bench_channels SOURCES bench_channels.cpp LIBS fire_livwo::fusion)
endif()
# fusion: the camera channel's visual update per frame (≈ 400 patches, 3 levels) and its insert.
if(TARGET fire_livwo::fusion AND TARGET fire_livwo::vision AND TARGET fire_livwo::detect_visual)
  fire_livwo_add_benchmark(bench_camera_channel SOURCES bench_camera_channel.cpp
                           LIBS fire_livwo::fusion)
endif()
# fusion: the LiDAR point filters per scan with the smoke-echo filter on and off (simulated scans).
if(TARGET fire_livwo::fusion AND TARGET fire_livwo::sim)
  fire_livwo_add_benchmark(bench_lidar_preprocessor SOURCES bench_lidar_preprocessor.cpp
                           LIBS fire_livwo::fusion fire_livwo::sim)
endif()
