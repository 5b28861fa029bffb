// mujoco_sim: the MuJoCo task simulator as a ROS node (see prospec/ros/sim_node.h).
#include <ros/ros.h>

#include <cstdio>
#include <exception>

#include "prospec/ros/sim_node.h"

int main(int argc, char** argv) {
  std::setvbuf(stdout, nullptr, _IOLBF, 0);  // each log line as it comes, also into a file
  ros::init(argc, argv, "mujoco_sim");
  ros::NodeHandle nh, private_nh("~");
  try {
    prospec::ros_bridge::MujocoSimNode node(nh, private_nh,
                                            prospec::ros_bridge::read_sim_node_options(private_nh));
    node.start();
    // One thread: stepping, rendering (GL context) and publishing stay on it.
    ros::spin();
  } catch (const std::exception& e) {
    ROS_FATAL("mujoco_sim: %s", e.what());
    return 1;
  }
  return 0;
}
