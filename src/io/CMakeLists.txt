# io: file formats (TUM trajectories, control-point and condition CSVs, calibration YAML) and
# the ROS1 bag reader/writer (librosbag-storage; optional). Heavy headers (yaml-cpp, rosbag,
# ROS messages) stay in the .cpp files.
if(NOT FIRE_LIVWO_HAVE_YAML_CPP)
  message(STATUS "fire_livwo: module io skipped (needs yaml-cpp)")
  return()
endif()

set(FIRE_LIVWO_IO_SOURCES tum_io.cpp csv_io.cpp calibration_io.cpp)
set(FIRE_LIVWO_IO_BAG OFF)
if(FIRE_LIVWO_HAVE_ROSBAG_STORAGE AND EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/bag_io.cpp")
  find_package(sensor_msgs QUIET)
  find_package(nav_msgs QUIET)
  if(sensor_msgs_FOUND AND nav_msgs_FOUND)
    set(FIRE_LIVWO_IO_BAG ON)
  endif()
endif()
if(FIRE_LIVWO_IO_BAG)
  list(APPEND FIRE_LIVWO_IO_SOURCES bag_io.cpp)
else()
  message(STATUS "fire_livwo: io without ROS bags (needs rosbag_storage, sensor_msgs, nav_msgs)")
  list(APPEND FIRE_LIVWO_IO_SOURCES bag_io_unavailable.cpp)
endif()

fire_livwo_add_module(io SOURCES ${FIRE_LIVWO_IO_SOURCES} DEPENDS fire_livwo::sensors
                      PACKAGES "yaml-cpp")
target_link_libraries(fire_livwo_io PRIVATE yaml-cpp)
if(FIRE_LIVWO_IO_BAG)
  # Consumers test FIRE_LIVWO_HAVE_ROSBAG_STORAGE to know whether BagReader/BagWriter work.
  target_compile_definitions(fire_livwo_io PUBLIC FIRE_LIVWO_HAVE_ROSBAG_STORAGE=1)
  target_include_directories(fire_livwo_io SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS}
                             ${sensor_msgs_INCLUDE_DIRS} ${nav_msgs_INCLUDE_DIRS})
  target_link_libraries(fire_livwo_io PRIVATE ${rosbag_storage_LIBRARIES})
endif()
