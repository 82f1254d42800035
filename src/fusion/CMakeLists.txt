# fusion: the odometry systems that wire core, factors and map together (LiDAR-inertial first).
fire_livwo_add_module(fusion
  SOURCES echo_verdict_cache.cpp frame_assembler.cpp lidar_echo_filter.cpp lidar_preprocessor.cpp lio_odometry.cpp liw_odometry.cpp
    rio_odometry.cpp livr_odometry.cpp
  DEPENDS fire_livwo::core fire_livwo::factors fire_livwo::map fire_livwo::detect fire_livwo::sensors
    fire_livwo::radar)

# The LiDAR–inertial–visual odometry (LIV, `run --mode base`) and the full system (`full`,
# `livrw`, `all`) need the vision module and the visual degeneracy detector, both OpenCV-backed:
# built only when they are.
if(TARGET fire_livwo::vision AND TARGET fire_livwo::detect_visual)
  target_sources(fire_livwo_fusion PRIVATE liv_odometry.cpp full_odometry.cpp)
  target_link_libraries(fire_livwo_fusion PUBLIC fire_livwo::vision fire_livwo::detect_visual)
  target_compile_definitions(fire_livwo_fusion PUBLIC FIRE_LIVWO_HAVE_LIV=1)
endif()
