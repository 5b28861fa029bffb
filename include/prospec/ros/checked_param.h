// A numeric private parameter with a lower bound, read once at start-up: a value below it stops
// the node with a message naming the parameter instead of running with it.
#pragma once

#include <ros/ros.h>

#include <sstream>
#include <stdexcept>
#include <string>

namespace prospec::ros_bridge {

// `fallback` when the parameter is not set. Throws std::invalid_argument "parameter ~name must
// be >= min, got value" when it is below `min`.
template <typename T>
T checked_param(const ros::NodeHandle& nh, const std::string& name, T fallback, T min) {
  T value = fallback;
  nh.param(name, value, fallback);
  if (value < min) {
    std::ostringstream message;
    message << "parameter ~" << name << " must be >= " << min << ", got " << value;
    throw std::invalid_argument(message.str());
  }
  return value;
}

}  // namespace prospec::ros_bridge
