if(NOT TARGET fire_livwo::radar)
  return()
endif()
fire_livwo_add_test(test_radar_ego_velocity SOURCES test_ego_velocity.cpp LIBS fire_livwo::radar)
fire_livwo_add_test(test_radar_preprocessing SOURCES test_radar_preprocessing.cpp
                    LIBS fire_livwo::radar)
if(TARGET fire_livwo::io)
  fire_livwo_add_test(test_radar_config SOURCES test_radar_config.cpp
                      LIBS fire_livwo::io fire_livwo::radar)
endif()
if(TARGET fire_livwo::io AND FIRE_LIVWO_HAVE_ROSBAG_STORAGE AND FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR)
  # Bags written by the library and the real TI radar + IMU bag (read from ../shared, never copied).
  fire_livwo_add_test(test_radar_bag SOURCES test_radar_bag_reader.cpp test_radar_real_bag.cpp
                      LIBS fire_livwo::io fire_livwo::radar)
  if(TARGET fire_livwo::fusion)
    # The radar–inertial odometry through the whole real bag.
    fire_livwo_add_test(test_rio_real_bag SOURCES test_rio_real_bag.cpp
                        LIBS fire_livwo::io fire_livwo::radar fire_livwo::fusion)
  endif()
endif()
