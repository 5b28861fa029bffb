// Message <-> runtime conversions of the prospec_agent node: observations in (with the checks
// only a message can fail: encoding, row stride), the task description, imagined-trajectory
// markers and training statistics out. No torch here.
#pragma once

#include <ros/time.h>
#include <visualization_msgs/MarkerArray.h>

#include <optional>
#include <string>
#include <vector>

#include "prospec/DescribeTask.h"
#include "prospec/Observation.h"
#include "prospec/TrainingStats.h"
#include "prospec/agent/agent_input.h"
#include "prospec/agent/candidate_trajectories.h"
#include "prospec/agent/imagination_check.h"
#include "prospec/agent/training_stats.h"

namespace prospec::ros_bridge {

// Fills `out` from `msg`. Returns a problem (and leaves `out` partly filled) when the image is
// not rgb8 or its data does not match its own width, height and step; rows are copied without
// their padding when step > 3 * width.
std::optional<std::string> to_agent_input(const prospec::Observation& msg, agent::AgentInput& out);

struct MarkerStyle {
  std::string frame = "world";
  double width = 0.01;         // line width of the other candidates (m)
  double chosen_width = 0.03;  // of the executed candidate (and of a realised track)
  agent::Rgba realised_colour{0.1f, 0.8f, 1.0f, 1.0f};  // cyan: where the body really went
  agent::Rgba answered_colour{1.0f, 0.2f, 1.0f, 0.9f};  // magenta: what was imagined for it
};

// DELETEALL first, then one LINE_STRIP per candidate (namespace "candidates", id = candidate
// index; the chosen one in namespace "chosen"), coloured by CQ rank, pose.orientation.w = 1.
visualization_msgs::MarkerArray to_marker_array(
    const std::vector<agent::CandidateTrajectory>& candidates, const ros::Time& stamp,
    const MarkerStyle& style);

// DELETEALL first, then for each track the true positions (namespace "realised", id = i, wide,
// realised_colour) and the imagined track they answer, from the same start (namespace
// "answered", id = i, thin, answered_colour).
visualization_msgs::MarkerArray to_realised_marker_array(
    const std::vector<agent::RealisedTrack>& tracks, const ros::Time& stamp,
    const MarkerStyle& style);

prospec::TrainingStats to_stats_message(const agent::TrainingStatsRecord& record,
                                        const ros::Time& stamp);

}  // namespace prospec::ros_bridge
