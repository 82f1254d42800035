if(NOT TARGET fire_livwo::io)
  return()
endif()
fire_livwo_add_test(test_io_file_formats SOURCES test_file_formats.cpp LIBS fire_livwo::io)
# The odometry configuration file: config/odometry.yaml and the key table of
# docs/configuration.md are checked against the code (FIRE_LIVWO_UPDATE_CONFIG_DOCS=1 rewrites them).
fire_livwo_add_test(test_io_odometry_config SOURCES test_odometry_config_io.cpp
                    LIBS fire_livwo::io yaml-cpp)
if(TARGET fire_livwo::detect_visual)
  target_compile_definitions(test_io_odometry_config PRIVATE FIRE_LIVWO_TEST_CAMERA_VALIDATE=1)
endif()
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
if(FIRE_LIVWO_HAVE_ROSBAG_STORAGE AND FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR AND FIRE_LIVWO_IO_OPENCV)
  # The message decoders (every layout, encoding and unit; malformed inputs) and the configured
  # bag reader with its presets; both reach the io module's private Livox message traits.
  fire_livwo_add_test(test_io_message_decoders SOURCES test_message_decoders.cpp
                      LIBS fire_livwo::io opencv_core opencv_imgcodecs)
  fire_livwo_add_test(test_io_sensor_bag_reader SOURCES test_sensor_bag_reader.cpp
                      LIBS fire_livwo::io fire_livwo::radar)
  # The topic routing as a live subscriber uses it (the ROS node).
  fire_livwo_add_test(test_io_sensor_message_router SOURCES test_sensor_message_router.cpp
                      LIBS fire_livwo::io)
  foreach(t IN ITEMS test_io_message_decoders test_io_sensor_bag_reader
                     test_io_sensor_message_router)
    target_include_directories(${t} PRIVATE "${PROJECT_SOURCE_DIR}/src/io")
    target_include_directories(${t} SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS}
                               "${FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR}" ${OpenCV_INCLUDE_DIRS})
    target_link_libraries(${t} PRIVATE ${FIRE_LIVWO_ROSBAG_LIBRARIES})
  endforeach()
endif()
