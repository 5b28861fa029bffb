#include "prospec/ros/sim_conversions.h"

#include <sensor_msgs/image_encodings.h>

#include <boost/make_shared.hpp>

namespace prospec::ros_bridge {

prospec::ObservationPtr to_observation_msg(sim::TimeStep&& ts, uint64_t seq,
                                           const core::TaskDescription& spec,
                                           const std::string& world_frame,
                                           const std::string& camera_frame) {
  auto msg = boost::make_shared<prospec::Observation>();
  msg->header.stamp = ros::Time(ts.sim_time);
  msg->header.frame_id = world_frame;
  msg->seq = seq;
  msg->episode = static_cast<uint32_t>(ts.episode);
  msg->step = static_cast<uint32_t>(ts.step);
  msg->first = ts.first;
  msg->last = ts.last;
  msg->terminal = ts.terminal;
  msg->reward = static_cast<float>(ts.reward);
  msg->discount = static_cast<float>(ts.discount);
  if (!ts.image.empty()) {
    msg->image.header.stamp = msg->header.stamp;
    msg->image.header.frame_id = camera_frame;
    msg->image.height = static_cast<uint32_t>(spec.image_height);
    msg->image.width = static_cast<uint32_t>(spec.image_width);
    msg->image.encoding = sensor_msgs::image_encodings::RGB8;
    msg->image.is_bigendian = 0;
    msg->image.step = static_cast<uint32_t>(spec.image_width * 3);
    msg->image.data = std::move(ts.image);
  }
  msg->state = std::move(ts.state);
  msg->body_positions.resize(ts.body_positions.size());
  for (size_t i = 0; i < ts.body_positions.size(); ++i) {
    msg->body_positions[i].x = ts.body_positions[i][0];
    msg->body_positions[i].y = ts.body_positions[i][1];
    msg->body_positions[i].z = ts.body_positions[i][2];
  }
  return msg;
}

}  // namespace prospec::ros_bridge
