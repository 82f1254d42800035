# fusion: the odometry systems that wire core, factors and map together (LiDAR-inertial first).
fire_livwo_add_module(fusion
  SOURCES frame_assembler.cpp lidar_preprocessor.cpp lio_odometry.cpp liw_odometry.cpp
    rio_odometry.cpp livr_odometry.cpp
  DEPENDS fire_livwo::core fire_livwo::factors fire_livwo::map fire_livwo::detect fire_livwo::sensors
    fire_livwo::radar)
