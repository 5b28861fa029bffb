#include "prospec/ros/agent_conversions.h"

#include <sensor_msgs/image_encodings.h>

namespace prospec::ros_bridge {

std::optional<std::string> to_agent_input(const prospec::Observation& msg, agent::AgentInput& out) {
  out.seq = msg.seq;
  out.stamp = msg.header.stamp.toSec();
  out.episode = msg.episode;
  out.step = msg.step;
  out.first = msg.first;
  out.last = msg.last;
  out.terminal = msg.terminal;
  out.reward = msg.reward;
  out.discount = msg.discount;
  out.state = msg.state;
  out.body_positions.clear();
  out.body_positions.reserve(msg.body_positions.size());
  for (const auto& p : msg.body_positions) out.body_positions.push_back({p.x, p.y, p.z});
  out.image_width = static_cast<int>(msg.image.width);
  out.image_height = static_cast<int>(msg.image.height);
  out.image.clear();
  if (msg.image.data.empty() && msg.image.width == 0) return std::nullopt;  // state only
  if (msg.image.encoding != sensor_msgs::image_encodings::RGB8) {
    return "image encoding is '" + msg.image.encoding + "', expected rgb8";
  }
  const size_t row = static_cast<size_t>(msg.image.width) * 3;
  if (msg.image.step < row ||
      msg.image.data.size() != static_cast<size_t>(msg.image.step) * msg.image.height) {
    return "image data (" + std::to_string(msg.image.data.size()) + " bytes, step " +
           std::to_string(msg.image.step) + ") does not match its " +
           std::to_string(msg.image.width) + "x" + std::to_string(msg.image.height) + " rgb8 size";
  }
  if (msg.image.step == row) {
    out.image = msg.image.data;
  } else {
    out.image.resize(row * msg.image.height);
    for (uint32_t y = 0; y < msg.image.height; ++y) {
      std::copy_n(msg.image.data.begin() + static_cast<size_t>(y) * msg.image.step, row,
                  out.image.begin() + y * row);
    }
  }
  return std::nullopt;
}

namespace {

visualization_msgs::Marker line_strip(const std::vector<agent::Point3>& points,
                                      const std::string& ns, int id, double width,
                                      const agent::Rgba& colour, const ros::Time& stamp,
                                      const MarkerStyle& style) {
  visualization_msgs::Marker m;
  m.header.frame_id = style.frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = id;
  m.type = visualization_msgs::Marker::LINE_STRIP;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;  // rviz rejects a zero quaternion
  m.scale.x = width;
  m.color.r = colour.r;
  m.color.g = colour.g;
  m.color.b = colour.b;
  m.color.a = colour.a;
  m.points.reserve(points.size());
  for (const auto& p : points) {
    geometry_msgs::Point q;
    q.x = p[0];
    q.y = p[1];
    q.z = p[2];
    m.points.push_back(q);
  }
  return m;
}

visualization_msgs::Marker delete_all(const ros::Time& stamp, const MarkerStyle& style) {
  visualization_msgs::Marker clear;
  clear.header.frame_id = style.frame;
  clear.header.stamp = stamp;
  clear.action = visualization_msgs::Marker::DELETEALL;
  clear.pose.orientation.w = 1.0;
  return clear;
}

}  // namespace

visualization_msgs::MarkerArray to_marker_array(
    const std::vector<agent::CandidateTrajectory>& candidates, const ros::Time& stamp,
    const MarkerStyle& style) {
  visualization_msgs::MarkerArray array;
  array.markers.push_back(delete_all(stamp, style));
  const int count = static_cast<int>(candidates.size());
  for (const auto& c : candidates) {
    array.markers.push_back(line_strip(c.points, c.chosen ? "chosen" : "candidates", c.index,
                                       c.chosen ? style.chosen_width : style.width,
                                       agent::rank_colour(c.rank, count), stamp, style));
  }
  return array;
}

visualization_msgs::MarkerArray to_realised_marker_array(
    const std::vector<agent::RealisedTrack>& tracks, const ros::Time& stamp,
    const MarkerStyle& style) {
  visualization_msgs::MarkerArray array;
  array.markers.push_back(delete_all(stamp, style));
  for (size_t i = 0; i < tracks.size(); ++i) {
    const int id = static_cast<int>(i);
    array.markers.push_back(line_strip(tracks[i].realised, "realised", id, style.chosen_width,
                                       style.realised_colour, stamp, style));
    array.markers.push_back(line_strip(tracks[i].imagined, "answered", id, style.width,
                                       style.answered_colour, stamp, style));
  }
  return array;
}

prospec::TrainingStats to_stats_message(const agent::TrainingStatsRecord& r,
                                        const ros::Time& stamp) {
  prospec::TrainingStats msg;
  msg.header.stamp = stamp;
  msg.env_steps = r.env_steps;
  msg.agent_steps = r.agent_steps;
  msg.updates = r.updates;
  msg.episode = r.episode;
  msg.episode_return = r.episode_return;
  msg.eval_return = r.eval_return;
  msg.eval_return_policy = r.eval_return_policy;
  msg.eval_return_planner = r.eval_return_planner;
  msg.critic_loss = r.critic_loss;
  msg.actor_loss = r.actor_loss;
  msg.alpha_loss = r.alpha_loss;
  msg.prediction_loss = r.prediction_loss;
  msg.cycle_loss = r.cycle_loss;
  msg.temperature = r.temperature;
  msg.updates_per_second = r.updates_per_second;
  msg.agent_steps_per_second = r.agent_steps_per_second;
  msg.planner_latency_ms = r.planner_latency_ms;
  msg.candidate_cq = r.candidate_cq;
  msg.imagined_position_error = r.imagined_position_error;
  msg.model_latent_error = r.model_latent_error;
  msg.still_latent_error = r.still_latent_error;
  msg.probe_loss = r.probe_loss;
  msg.probe_heldout_error = r.probe_heldout_error;
  msg.imagination_checks = r.imagination_checks;
  return msg;
}

}  // namespace prospec::ros_bridge
