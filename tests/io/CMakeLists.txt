if(NOT TARGET fire_livwo::io)
  return()
endif()
fire_livwo_add_test(test_io_file_formats SOURCES test_file_formats.cpp LIBS fire_livwo::io)
if(FIRE_LIVWO_HAVE_ROSBAG_STORAGE AND FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR AND TARGET fire_livwo::sim)
  # The test writes hand-made bags (other drivers' layouts, damaged messages) with rosbag itself.
  fire_livwo_add_test(test_io_bag SOURCES test_bag_io.cpp LIBS fire_livwo::io fire_livwo::sim)
  target_include_directories(test_io_bag SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS}
                             "${FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR}")
  target_link_libraries(test_io_bag PRIVATE ${FIRE_LIVWO_ROSBAG_LIBRARIES})
  # Malformed bags and messages (issue 12 hardening); reaches the io module's private codec.
  fire_livwo_add_test(test_io_bag_hardening SOURCES test_bag_hardening.cpp
                      LIBS fire_livwo::io fire_livwo::radar)
  target_include_directories(test_io_bag_hardening PRIVATE "${PROJECT_SOURCE_DIR}/src/io")
  target_include_directories(test_io_bag_hardening SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS}
                             "${FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR}")
  target_link_libraries(test_io_bag_hardening PRIVATE ${FIRE_LIVWO_ROSBAG_LIBRARIES})
endif()
