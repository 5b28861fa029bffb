#include "prospec/ros/action_checks.h"

#include <cmath>

namespace prospec::ros_bridge {

std::string action_problem(const std::vector<float>& values, const core::TaskDescription& spec) {
  if (values.size() != static_cast<size_t>(spec.action_dim))
    return "action has " + std::to_string(values.size()) + " values, task " + spec.task +
           " needs " + std::to_string(spec.action_dim);
  for (size_t i = 0; i < values.size(); ++i)
    if (!std::isfinite(values[i])) return "action value " + std::to_string(i) + " is not finite";
  return "";
}

bool action_out_of_bounds(const std::vector<float>& values, const core::TaskDescription& spec) {
  for (size_t i = 0; i < values.size() && i < spec.action_low.size(); ++i)
    if (values[i] < spec.action_low[i] || values[i] > spec.action_high[i]) return true;
  return false;
}

}  // namespace prospec::ros_bridge
