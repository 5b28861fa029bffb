// Who may publish on a topic a node listens to. In ROS 1 any node may publish on any topic (a
// second launch, a rosbag play, a misnamed remap), so each node takes its inputs only from the
// nodes it is paired with, told apart by the caller id of the message's connection header
// (ros::MessageEvent::getPublisherName()). No ROS types here: tested without a master.
#pragma once

#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace prospec::ros_bridge {

class PublisherFilter {
 public:
  // `allowed`: fully resolved node names ("/prospec"); "*" allows every publisher. An empty
  // list allows nobody.
  explicit PublisherFilter(std::vector<std::string> allowed = {});

  bool allows(const std::string& publisher) const;
  // Counts one refused message of `publisher` and returns the one-line reason for the log, e.g.
  // "refused observation 12 from /intruder: not /mujoco_sim (~allowed_observation_publishers);
  // 3 refused from it so far".
  std::string refuse(const std::string& what, const std::string& publisher,
                     const std::string& param);
  uint64_t refused() const { return refused_; }
  uint64_t refused_from(const std::string& publisher) const;
  // "/a, /b", "any publisher" or "nobody".
  std::string allowed_list() const;
  const std::vector<std::string>& allowed() const { return allowed_; }

 private:
  std::vector<std::string> allowed_;
  bool any_ = false;
  uint64_t refused_ = 0;
  std::map<std::string, uint64_t> refused_by_;
};

// Splits "a, b c" (commas and/or whitespace) into names, dropping empty ones.
std::vector<std::string> split_names(const std::string& text);

}  // namespace prospec::ros_bridge
