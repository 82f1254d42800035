# The ROS node live (docs/ros.md): roscore on loopback, fire_livwo_node started by its launch file
# (config/ros/fire_livwo.launch) with the simulator preset, a short simulated bag (15 s of the
# wheel corridor test clip, light LiDAR) replayed with `rosbag play`, the output topics checked
# (check_ros_node.sh, check_ros_topics.py). Needs the node, the CLI (to simulate the bag) and
# roscore / roslaunch / rosbag / rospy (scripts/debian-packages.txt).
if(NOT TARGET fire_livwo_node OR NOT TARGET fire_livwo_cli OR NOT TARGET fire_livwo::sim)
  return()
endif()
find_program(FIRE_LIVWO_ROSCORE roscore)
find_program(FIRE_LIVWO_ROSBAG rosbag)
find_program(FIRE_LIVWO_ROSLAUNCH roslaunch)
if(NOT FIRE_LIVWO_ROSCORE OR NOT FIRE_LIVWO_ROSBAG OR NOT FIRE_LIVWO_ROSLAUNCH)
  message(STATUS "fire_livwo: live ROS node test skipped (roscore, roslaunch or rosbag not found)")
  return()
endif()
add_test(NAME ros_node_live_simulator_bag
         COMMAND bash "${CMAKE_CURRENT_SOURCE_DIR}/check_ros_node.sh"
                 --node $<TARGET_FILE:fire_livwo_node> --cli $<TARGET_FILE:fire_livwo_cli>
                 --preset "${PROJECT_SOURCE_DIR}/config/presets/simulator.yaml"
                 --scenario "${PROJECT_SOURCE_DIR}/tests/fusion/data/wheel_corridor.yaml"
                 --checker "${CMAKE_CURRENT_SOURCE_DIR}/check_ros_topics.py"
                 --launch "${PROJECT_SOURCE_DIR}/config/ros/fire_livwo.launch"
                 --package-path "${PROJECT_BINARY_DIR}/ros"
                 --work "${CMAKE_CURRENT_BINARY_DIR}/live")
# The script has its own timeout (it cleans up roscore and the node); ctest's is the backstop.
set_tests_properties(ros_node_live_simulator_bag PROPERTIES TIMEOUT 300 RUN_SERIAL TRUE
                     LABELS "ros;live")
