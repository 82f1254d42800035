if(NOT TARGET fire_livwo::radar)
  return()
endif()
fire_livwo_add_test(test_radar_ego_velocity SOURCES test_ego_velocity.cpp LIBS fire_livwo::radar)
fire_livwo_add_test(test_radar_preprocessing SOURCES test_radar_preprocessing.cpp
                    LIBS fire_livwo::radar)
if(TARGET fire_livwo::io)
  # The radar configuration file and the real TI radar + IMU bag (read from ../shared, never copied).
  fire_livwo_add_test(test_radar_real SOURCES test_radar_config.cpp test_radar_real_bag.cpp
                      LIBS fire_livwo::io fire_livwo::radar)
endif()
