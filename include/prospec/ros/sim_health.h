// The simulator's health for /diagnostics, from counters the node keeps over one interval.
// ROS-free, so its levels are unit-tested (test/ros/sim_health_test.cpp).
//   WARN  free-running slower than 90 % of ~real_time_factor (the agent sees a slower world than
//         it was told); an episode ended by a MuJoCo instability in the interval; lock-step
//         observations published again (unanswered for ~republish_after s) in the interval
//   OK    otherwise
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace prospec::ros_bridge {

struct SimInterval {
  double wall_seconds = 0;     // length of the interval
  double sim_seconds = 0;      // sim time advanced in it
  uint64_t steps = 0;          // agent steps published in it
  uint64_t instabilities = 0;  // episodes ended by instability in it
  uint64_t republished = 0;    // lock-step re-sends in it
  uint64_t total_instabilities = 0, total_republished = 0;
  bool lock_step = true;
  double real_time_factor = 1.0;  // asked for (free-running)
};

struct SimHealth {
  bool warn = false;
  std::string message;
  std::vector<std::pair<std::string, std::string>> values;
};

SimHealth assess_sim_health(const SimInterval& interval);

}  // namespace prospec::ros_bridge
