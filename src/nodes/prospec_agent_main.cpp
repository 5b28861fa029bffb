// prospec_agent: learns and acts on the simulator's observations (see prospec/ros/agent_node.h).
#include <ros/ros.h>

#include <exception>

#include "prospec/core/malloc_tuning.h"
#include "prospec/ros/agent_node.h"

int main(int argc, char** argv) {
  // As in prospec_train: big blocks stay in the heap, not mmap/munmap on every update.
  prospec::core::keep_freed_memory_in_process();
  ros::init(argc, argv, "prospec");
  ros::NodeHandle nh, private_nh("~");
  try {
    auto options = prospec::ros_bridge::read_agent_node_options(private_nh);
    prospec::ros_bridge::AgentNode node(nh, private_nh, std::move(options));
    node.spin();
  } catch (const std::exception& e) {
    ROS_FATAL("prospec_agent: %s", e.what());
    return 1;
  }
  return 0;
}
