// fire_livwo_node: the odometry as a ROS1 node (livwo_node.hpp, docs/ros.md).
#include <cstdio>
#include <exception>

#include <ros/ros.h>

#include "livwo_node.hpp"

int main(int argc, char** argv) {
  ros::init(argc, argv, "fire_livwo");
  ros::NodeHandle nh;
  ros::NodeHandle pnh("~");
  try {
    fire_livwo::ros_node::LivwoNode node(nh, pnh, fire_livwo::ros_node::NodeParams::read(pnh));
    ros::spin();
    // rosconsole is shut down with the node: the counts go to stdout directly.
    std::printf("%s\n", node.summary().c_str());
    std::fflush(stdout);
  } catch (const std::exception& e) {
    ROS_FATAL("fire_livwo_node: %s", e.what());
    return 1;
  }
  return 0;
}
