// observation_assembler: the agent on a robot's standard topics (see
// prospec/ros/observation_assembler_node.h).
#include <ros/ros.h>

#include <cstdio>
#include <exception>

#include "prospec/ros/observation_assembler_node.h"

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each log line as it comes, also into a file
  ros::init(argc, argv, "observation_assembler");
  ros::NodeHandle nh, private_nh("~");
  try {
    prospec::ros_bridge::ObservationAssemblerNode node(
        nh, private_nh, prospec::ros_bridge::read_assembler_node_options(private_nh));
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("observation_assembler: %s", e.what());
    return 1;
  }
  return 0;
}
