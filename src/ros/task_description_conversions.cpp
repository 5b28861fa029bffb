#include "prospec/ros/task_description_conversions.h"

#include <sensor_msgs/image_encodings.h>

namespace prospec::ros_bridge {

void fill_describe_response(const core::TaskDescription& spec, bool lock_step,
                            prospec::DescribeTask::Response& res) {
  res.task = spec.task;
  res.image_width = static_cast<uint32_t>(spec.image_width);
  res.image_height = static_cast<uint32_t>(spec.image_height);
  res.image_encoding = spec.image_width > 0 ? sensor_msgs::image_encodings::RGB8 : "";
  res.state_dim = static_cast<uint32_t>(spec.state_dim);
  res.action_dim = static_cast<uint32_t>(spec.action_dim);
  res.action_low.assign(spec.action_low.begin(), spec.action_low.end());
  res.action_high.assign(spec.action_high.begin(), spec.action_high.end());
  res.control_timestep = spec.control_timestep;
  res.action_repeat = static_cast<uint32_t>(spec.action_repeat);
  res.episode_length = static_cast<uint32_t>(spec.episode_length);
  res.body_names = spec.body_names;
  res.lock_step = lock_step;
}

core::TaskDescription to_task_description(const prospec::DescribeTask::Response& res) {
  core::TaskDescription t;
  t.task = res.task;
  t.image_width = static_cast<int>(res.image_width);
  t.image_height = static_cast<int>(res.image_height);
  t.state_dim = static_cast<int>(res.state_dim);
  t.action_dim = static_cast<int>(res.action_dim);
  t.action_low.assign(res.action_low.begin(), res.action_low.end());
  t.action_high.assign(res.action_high.begin(), res.action_high.end());
  t.control_timestep = res.control_timestep;
  t.action_repeat = static_cast<int>(res.action_repeat);
  t.episode_length = static_cast<int>(res.episode_length);
  t.body_names = res.body_names;
  return t;
}

}  // namespace prospec::ros_bridge
