// prospec::sim values <-> ROS messages for the mujoco_sim node.
#pragma once

#include <string>

#include "prospec/DescribeTask.h"
#include "prospec/Observation.h"
#include "prospec/sim/environment.h"

namespace prospec::ros_bridge {

// Moves the state and image out of `ts` (no pixel copy). The stamp is the sim time; the
// header's frame is `world_frame` (body_positions), the image's `camera_frame`.
prospec::ObservationPtr to_observation_msg(sim::TimeStep&& ts, uint64_t seq,
                                           const core::TaskDescription& spec,
                                           const std::string& world_frame,
                                           const std::string& camera_frame);

}  // namespace prospec::ros_bridge
