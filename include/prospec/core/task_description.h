// The task as a simulator (sim::Environment::spec()) or a robot describes it to an agent, and as
// the DescribeTask service carries it. Plain C++ (no torch, no ROS), so the simulator, both ROS
// nodes, the agent runtime and the trainer share this one type.
#pragma once

#include <string>
#include <vector>

namespace prospec::core {

struct TaskDescription {
  std::string task;
  int state_dim = 0, action_dim = 0;
  std::vector<double> action_low, action_high;
  int image_width = 0, image_height = 0;  // 0 in state-only mode (nothing rendered)
  int action_repeat = 1;
  double control_timestep = 0;          // sim seconds per agent step
  int episode_length = 0;               // agent steps per episode (1000 env steps / repeat)
  std::vector<std::string> body_names;  // names of the observations' body positions
};

// The middle of the action box: the answer when there is no action of the agent's own yet.
inline std::vector<double> neutral_action(const TaskDescription& task) {
  std::vector<double> action(task.action_dim);
  for (int i = 0; i < task.action_dim; ++i) {
    action[i] = 0.5 * (task.action_low[i] + task.action_high[i]);
  }
  return action;
}

}  // namespace prospec::core
