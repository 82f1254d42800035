# ros: the ROS1 node fire_livwo_node (docs/ros.md): a preset's topics through `fire_livwo run`'s
# pipeline, live. Built when roscpp, topic_tools and the message headers (sensor_msgs, nav_msgs,
# std_msgs, geometry_msgs, tf2_msgs) are found, unless FIRE_LIVWO_BUILD_ROS=OFF. Debian's
# catkin-built configs run Python helpers: configure with -DPython3_EXECUTABLE=/usr/bin/python3
# (scripts/build.sh does).
find_package(roscpp QUIET)
find_package(topic_tools QUIET)
# The message packages are header-only; their catkin configs need genmsg, so look for the
# headers directly (as src/io does).
find_path(FIRE_LIVWO_ROS_NODE_MSGS_INCLUDE_DIR NAMES nav_msgs/Path.h)
set(ros_missing "")
if(NOT roscpp_FOUND)
  list(APPEND ros_missing roscpp)
endif()
if(NOT topic_tools_FOUND)
  list(APPEND ros_missing topic_tools)
endif()
foreach(h nav_msgs/Path.h nav_msgs/Odometry.h sensor_msgs/PointCloud2.h std_msgs/String.h
          std_msgs/Float64.h std_msgs/UInt64.h geometry_msgs/TransformStamped.h tf2_msgs/TFMessage.h)
  if(NOT FIRE_LIVWO_ROS_NODE_MSGS_INCLUDE_DIR
     OR NOT EXISTS "${FIRE_LIVWO_ROS_NODE_MSGS_INCLUDE_DIR}/${h}")
    list(APPEND ros_missing ${h})
  endif()
endforeach()
if(NOT TARGET fire_livwo_run OR NOT FIRE_LIVWO_HAVE_ROSBAG_STORAGE)
  list(APPEND ros_missing "fire_livwo_run and io with ROS bags")
endif()
# AUTO (the default) builds the node when ROS is found; a cached ON/OFF is never overridden by
# what this configure found, so installing ROS later needs no cache edit.
set(FIRE_LIVWO_BUILD_ROS AUTO CACHE STRING
    "Build the ROS1 node fire_livwo_node: ON, OFF or AUTO (ON when ROS is found)")
set_property(CACHE FIRE_LIVWO_BUILD_ROS PROPERTY STRINGS AUTO ON OFF)
string(TOUPPER "${FIRE_LIVWO_BUILD_ROS}" ros_choice)
if(NOT ros_choice MATCHES "^(AUTO|ON|OFF|TRUE|FALSE|YES|NO|1|0)$")
  message(FATAL_ERROR "fire_livwo: FIRE_LIVWO_BUILD_ROS = '${FIRE_LIVWO_BUILD_ROS}': must be AUTO, "
                      "ON or OFF")
endif()
string(REPLACE ";" ", " ros_missing_text "${ros_missing}")
if(ros_choice STREQUAL "AUTO")
  if(ros_missing)
    message(STATUS "fire_livwo: ROS node skipped (missing: ${ros_missing_text})")
    return()
  endif()
elseif(NOT ros_choice)
  message(STATUS "fire_livwo: ROS node skipped (FIRE_LIVWO_BUILD_ROS=${FIRE_LIVWO_BUILD_ROS})")
  return()
elseif(ros_missing)
  message(FATAL_ERROR "fire_livwo: FIRE_LIVWO_BUILD_ROS=${FIRE_LIVWO_BUILD_ROS}, but "
                      "${ros_missing_text} not found (Debian: scripts/debian-packages.txt)")
endif()
message(STATUS "fire_livwo: ROS node fire_livwo_node: ON")

add_executable(fire_livwo_node main.cpp livwo_node.cpp ros_conversions.cpp)
set_target_properties(fire_livwo_node PROPERTIES
                      RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
target_include_directories(fire_livwo_node SYSTEM PRIVATE ${roscpp_INCLUDE_DIRS}
                           ${topic_tools_INCLUDE_DIRS} "${FIRE_LIVWO_ROS_NODE_MSGS_INCLUDE_DIR}")
target_link_libraries(fire_livwo_node PRIVATE fire_livwo_run ${topic_tools_LIBRARIES}
                      ${roscpp_LIBRARIES})
fire_livwo_target_defaults(fire_livwo_node)
# roslaunch finds a node as a package's executable (config/ros/fire_livwo.launch): the build's
# ros/fire_livwo/ holds a package.xml and a link to the node (ROS_PACKAGE_PATH=BUILD/ros); an
# install puts them where catkin's packages live (share/fire_livwo, lib/fire_livwo).
set(ros_package_dir "${PROJECT_BINARY_DIR}/ros/fire_livwo")
configure_file(package.xml.in "${ros_package_dir}/package.xml" @ONLY)
add_custom_command(TARGET fire_livwo_node POST_BUILD
                   COMMAND ${CMAKE_COMMAND} -E create_symlink $<TARGET_FILE:fire_livwo_node>
                           "${ros_package_dir}/fire_livwo_node"
                   VERBATIM)
install(TARGETS fire_livwo_node RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS fire_livwo_node RUNTIME DESTINATION lib/fire_livwo)  # catkin's libexec layout
install(FILES "${ros_package_dir}/package.xml" DESTINATION ${CMAKE_INSTALL_DATAROOTDIR}/fire_livwo)
