// The checks every node that takes the agent's actions makes (mujoco_sim, observation_assembler):
// plain functions of the task, no ROS types, so both share them.
#pragma once

#include <string>
#include <vector>

#include "prospec/core/task_description.h"

namespace prospec::ros_bridge {

// "" when `values` is a valid action for `spec` (right length, all finite), else why not.
// Out-of-bound values are valid: the Environment clips them.
std::string action_problem(const std::vector<float>& values, const core::TaskDescription& spec);

// True when some value lies outside the spec's bounds (it will be clipped).
bool action_out_of_bounds(const std::vector<float>& values, const core::TaskDescription& spec);

}  // namespace prospec::ros_bridge
