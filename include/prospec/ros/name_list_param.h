// Reads a parameter that lists node names, given either as a YAML list or as one string
// ("a, b" or "a b"), and resolves each name in `nh`'s namespace ("*" stays as it is).
#pragma once

#include <ros/ros.h>

#include <optional>
#include <string>
#include <vector>

namespace prospec::ros_bridge {

// nullopt when the parameter is not set. Throws std::invalid_argument naming the parameter when
// it is neither a string nor a list of strings.
std::optional<std::vector<std::string>> read_name_list_param(const ros::NodeHandle& param_nh,
                                                             const std::string& param,
                                                             const ros::NodeHandle& resolve_nh);

}  // namespace prospec::ros_bridge
