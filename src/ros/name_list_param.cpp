#include "prospec/ros/name_list_param.h"

#include <stdexcept>

#include "prospec/ros/publisher_filter.h"

namespace prospec::ros_bridge {

std::optional<std::vector<std::string>> read_name_list_param(const ros::NodeHandle& param_nh,
                                                             const std::string& param,
                                                             const ros::NodeHandle& resolve_nh) {
  XmlRpc::XmlRpcValue value;
  if (!param_nh.getParam(param, value)) return std::nullopt;
  std::vector<std::string> names;
  const std::string where = "parameter " + param_nh.resolveName(param);
  if (value.getType() == XmlRpc::XmlRpcValue::TypeString) {
    names = split_names(static_cast<std::string>(value));
  } else if (value.getType() == XmlRpc::XmlRpcValue::TypeArray) {
    for (int i = 0; i < value.size(); ++i) {
      if (value[i].getType() != XmlRpc::XmlRpcValue::TypeString)
        throw std::invalid_argument(where + " must list node names (item " + std::to_string(i) +
                                    " is not a string)");
      for (auto& name : split_names(static_cast<std::string>(value[i]))) names.push_back(name);
    }
  } else {
    throw std::invalid_argument(where + " must be a list of node names or one string");
  }
  for (auto& name : names) {
    if (name == "*") continue;
    try {
      name = resolve_nh.resolveName(name, false);
    } catch (const ros::InvalidNameException& e) {
      throw std::invalid_argument(where + ": '" + name + "' is not a valid node name");
    }
  }
  return names;
}

}  // namespace prospec::ros_bridge
