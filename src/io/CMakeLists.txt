# io: file formats (TUM trajectories, control-point and condition CSVs, calibration YAML) and
# the ROS1 bag reader/writer (librosbag-storage; optional). Heavy headers (yaml-cpp, rosbag,
# ROS messages) stay in the .cpp files.
if(NOT FIRE_LIVWO_HAVE_YAML_CPP)
  message(STATUS "fire_livwo: module io skipped (needs yaml-cpp)")
  return()
endif()

set(FIRE_LIVWO_IO_SOURCES tum_io.cpp csv_io.cpp calibration_io.cpp radar_config_io.cpp)
set(FIRE_LIVWO_IO_BAG OFF)
if(FIRE_LIVWO_HAVE_ROSBAG_STORAGE)
  # The message packages are header-only; their catkin configs need genmsg, so look for the
  # headers directly.
  find_path(FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR NAMES sensor_msgs/PointCloud2.h nav_msgs/Odometry.h
            std_msgs/Float64.h)
  # rosbag_storage's config lists neither rostime nor roscpp_serialization, which the message
  # code calls directly.
  find_library(FIRE_LIVWO_ROSTIME_LIBRARY rostime)
  find_library(FIRE_LIVWO_ROSCPP_SERIALIZATION_LIBRARY roscpp_serialization)
  find_library(FIRE_LIVWO_CPP_COMMON_LIBRARY cpp_common)
  if(FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR AND EXISTS "${FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR}/nav_msgs/Odometry.h"
     AND EXISTS "${FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR}/std_msgs/Float64.h" AND FIRE_LIVWO_ROSTIME_LIBRARY
     AND FIRE_LIVWO_ROSCPP_SERIALIZATION_LIBRARY AND FIRE_LIVWO_CPP_COMMON_LIBRARY)
    set(FIRE_LIVWO_IO_BAG ON)
  endif()
endif()
if(FIRE_LIVWO_IO_BAG)
  list(APPEND FIRE_LIVWO_IO_SOURCES bag_structure.cpp bag_codec.cpp bag_reader.cpp bag_writer.cpp
       radar_bag_reader.cpp)
else()
  message(STATUS "fire_livwo: io without ROS bags (needs rosbag_storage and the sensor_msgs, nav_msgs, std_msgs headers)")
  list(APPEND FIRE_LIVWO_IO_SOURCES bag_io_unavailable.cpp)
endif()

fire_livwo_add_module(io SOURCES ${FIRE_LIVWO_IO_SOURCES} DEPENDS fire_livwo::sensors fire_livwo::radar
                      PACKAGES "yaml-cpp")
target_link_libraries(fire_livwo_io PRIVATE yaml-cpp)
if(FIRE_LIVWO_IO_BAG)
  # Consumers test FIRE_LIVWO_HAVE_ROSBAG_STORAGE to know whether BagReader/BagWriter work.
  target_compile_definitions(fire_livwo_io PUBLIC FIRE_LIVWO_HAVE_ROSBAG_STORAGE=1)
  target_include_directories(fire_livwo_io SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS}
                             "${FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR}")
  set(FIRE_LIVWO_ROSBAG_LIBRARIES ${rosbag_storage_LIBRARIES} "${FIRE_LIVWO_ROSTIME_LIBRARY}"
      "${FIRE_LIVWO_ROSCPP_SERIALIZATION_LIBRARY}" "${FIRE_LIVWO_CPP_COMMON_LIBRARY}"
      CACHE INTERNAL "libraries for code that includes rosbag headers")
  target_link_libraries(fire_livwo_io PRIVATE ${FIRE_LIVWO_ROSBAG_LIBRARIES})
endif()
