# io: file formats (TUM trajectories, control-point and condition CSVs, calibration YAML) and
# the ROS1 bag reader/writer (librosbag-storage; optional). Heavy headers (yaml-cpp, rosbag,
# ROS messages) stay in the .cpp files.
if(NOT FIRE_LIVWO_HAVE_YAML_CPP)
  message(STATUS "fire_livwo: module io skipped (needs yaml-cpp)")
  return()
endif()

set(FIRE_LIVWO_IO_SOURCES tum_io.cpp csv_io.cpp calibration_io.cpp radar_config_io.cpp
    sensor_bag_config_io.cpp odometry_config_io.cpp)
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
  # The bag check decompresses bz2 and lz4 chunks itself (bag_structure.cpp), with the libraries
  # librosbag-storage uses.
  find_package(BZip2 QUIET)
  find_library(FIRE_LIVWO_ROSLZ4_LIBRARY roslz4)
  find_path(FIRE_LIVWO_ROSLZ4_INCLUDE_DIR NAMES roslz4/lz4s.h)
  if(FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR AND EXISTS "${FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR}/nav_msgs/Odometry.h"
     AND EXISTS "${FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR}/std_msgs/Float64.h" AND FIRE_LIVWO_ROSTIME_LIBRARY
     AND FIRE_LIVWO_ROSCPP_SERIALIZATION_LIBRARY AND FIRE_LIVWO_CPP_COMMON_LIBRARY
     AND BZIP2_FOUND AND FIRE_LIVWO_ROSLZ4_LIBRARY AND FIRE_LIVWO_ROSLZ4_INCLUDE_DIR)
    set(FIRE_LIVWO_IO_BAG ON)
  endif()
endif()
if(FIRE_LIVWO_IO_BAG)
  list(APPEND FIRE_LIVWO_IO_SOURCES bag_structure.cpp bag_codec.cpp bag_reader.cpp bag_writer.cpp
       radar_bag_reader.cpp message_decoders.cpp sensor_message_router.cpp
       sensor_bag_reader.cpp)
else()
  message(STATUS "fire_livwo: io without ROS bags (needs rosbag_storage, roslz4, bzip2 and the sensor_msgs, nav_msgs, std_msgs headers)")
  list(APPEND FIRE_LIVWO_IO_SOURCES bag_io_unavailable.cpp)
endif()

fire_livwo_add_module(io SOURCES ${FIRE_LIVWO_IO_SOURCES} DEPENDS fire_livwo::sensors fire_livwo::radar
                      PACKAGES "yaml-cpp")
target_link_libraries(fire_livwo_io PRIVATE yaml-cpp)
# The odometry configuration file (odometry_config_io.cpp) holds the keys of the LiDAR, radar,
# map and detector configurations (header-only) and of the camera channel, whose validation
# needs the visual degeneracy detector (compiled with OpenCV): without it the camera keys are
# read and range-checked but not validated together.
target_link_libraries(fire_livwo_io PUBLIC fire_livwo::map fire_livwo::detect)
if(TARGET fire_livwo::detect_visual)
  target_link_libraries(fire_livwo_io PRIVATE fire_livwo::detect_visual)
  target_compile_definitions(fire_livwo_io PRIVATE FIRE_LIVWO_IO_HAVE_CAMERA_CONFIG=1)
endif()
# The camera decoders demosaic Bayer images and decode CompressedImage (JPEG, PNG) with OpenCV;
# without it those encodings are refused with a message saying so.
set(FIRE_LIVWO_IO_OPENCV OFF CACHE INTERNAL "io decodes Bayer and compressed images (OpenCV)")
if(FIRE_LIVWO_IO_BAG AND FIRE_LIVWO_HAVE_OPENCV AND TARGET opencv_imgcodecs)
  set(FIRE_LIVWO_IO_OPENCV ON CACHE INTERNAL "io decodes Bayer and compressed images (OpenCV)")
  target_compile_definitions(fire_livwo_io PRIVATE FIRE_LIVWO_IO_HAVE_OPENCV=1)
  target_include_directories(fire_livwo_io SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(fire_livwo_io PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
  set_property(GLOBAL APPEND PROPERTY FIRE_LIVWO_PACKAGES "OpenCV COMPONENTS core imgproc imgcodecs")
endif()
if(FIRE_LIVWO_IO_BAG)
  # Consumers test FIRE_LIVWO_HAVE_ROSBAG_STORAGE to know whether BagReader/BagWriter work.
  target_compile_definitions(fire_livwo_io PUBLIC FIRE_LIVWO_HAVE_ROSBAG_STORAGE=1)
  target_include_directories(fire_livwo_io SYSTEM PRIVATE ${rosbag_storage_INCLUDE_DIRS}
                             "${FIRE_LIVWO_ROS_MSGS_INCLUDE_DIR}" "${FIRE_LIVWO_ROSLZ4_INCLUDE_DIR}")
  # Plain library paths (as for rosbag): the exported static target then needs no find_dependency.
  target_link_libraries(fire_livwo_io PRIVATE ${BZIP2_LIBRARIES} "${FIRE_LIVWO_ROSLZ4_LIBRARY}")
  set(FIRE_LIVWO_ROSBAG_LIBRARIES ${rosbag_storage_LIBRARIES} "${FIRE_LIVWO_ROSTIME_LIBRARY}"
      "${FIRE_LIVWO_ROSCPP_SERIALIZATION_LIBRARY}" "${FIRE_LIVWO_CPP_COMMON_LIBRARY}"
      CACHE INTERNAL "libraries for code that includes rosbag headers")
  target_link_libraries(fire_livwo_io PRIVATE ${FIRE_LIVWO_ROSBAG_LIBRARIES})
endif()
