// prospec_agent: learns and acts on the simulator's observations (see prospec/ros/agent_node.h).
#include <ros/ros.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <exception>

#include "prospec/core/error_text.h"
#include "prospec/core/malloc_tuning.h"
#include "prospec/ros/agent_node.h"

namespace {
volatile std::sig_atomic_t g_stop = 0;
// The node's abandon flag once the node exists: a stop does not wait for an update in flight.
std::atomic<std::atomic<bool>*> g_abandon{nullptr};
static_assert(std::atomic<bool>::is_always_lock_free && decltype(g_abandon)::is_always_lock_free,
              "the signal handler stores into these atomics");
void on_stop_signal(int) {
  g_stop = 1;
  if (auto* flag = g_abandon.load()) flag->store(true);
}
}  // namespace

int main(int argc, char** argv) {
  // As in prospec_train: big blocks stay in the heap, not mmap/munmap on every update.
  prospec::core::keep_freed_memory_in_process();
  // Each log line as it comes, also when stdout is a file or a pipe (roslaunch > run.log).
  std::setvbuf(stdout, nullptr, _IOLBF, 0);
  // SIGINT (Ctrl-C, roslaunch's first signal) and SIGTERM (its escalation after 15 s): stop
  // after the step under way and autosave, with roscpp still up for the last log lines (its
  // own SIGINT handler would shut it down first, see AgentNode::spin).
  ros::init(argc, argv, "prospec", ros::init_options::NoSigintHandler);
  std::signal(SIGINT, on_stop_signal);
  std::signal(SIGTERM, on_stop_signal);
  ros::NodeHandle nh, private_nh("~");
  try {
    auto options = prospec::ros_bridge::read_agent_node_options(private_nh);
    prospec::ros_bridge::AgentNode node(nh, private_nh, std::move(options));
    g_abandon.store(&node.abandon_flag());
    if (g_stop) node.abandon_flag().store(true);  // a signal during the start
    node.spin([] { return g_stop != 0; });
    g_abandon.store(nullptr);
  } catch (const std::exception& e) {
    ROS_DEBUG("prospec_agent: %s", prospec::core::error_detail(e).c_str());
    ROS_FATAL("prospec_agent: %s", prospec::core::error_text(e).c_str());
    return 1;
  }
  return 0;
}
