// What the agent runtime receives from a simulator or robot, and what it knows of the task.
// Plain C++ (no ROS, no torch): the ROS node converts its messages into these, and the runtime
// checks them (check_input) before anything touches the replay or the networks.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "prospec/core/task_description.h"

namespace prospec::agent {

// One observation (one agent step) of the environment.
struct AgentInput {
  int stream = 0;    // which simulator (0 .. RuntimeOptions::streams - 1)
  uint64_t seq = 0;  // strictly increasing over a simulator's life
  // The observation's time stamp (s, the simulator's clock): the statistics report the stamp
  // of the latest observation taken together with the counters it brought.
  double stamp = 0;
  uint32_t episode = 0, step = 0;
  bool first = false, last = false, terminal = false;
  double reward = 0, discount = 1;
  int image_width = 0, image_height = 0;
  std::vector<uint8_t> image;  // rgb8, rows top-down, empty in state mode
  std::vector<float> state;
  std::vector<std::array<double, 3>> body_positions;
};

// Why an observation cannot be used, or nullopt when it can. `need_image`: pixels mode.
// Checks image size, state length, body count and that every number is finite. A non-finite
// reward is reported separately (reward_problem) because the observation itself may still
// start a new episode segment.
std::optional<std::string> check_input(const AgentInput& input, const core::TaskDescription& task,
                                       bool need_image);
std::optional<std::string> reward_problem(const AgentInput& input);
// Why `inputs` cannot be taken together by an agent of `streams` streams (one names a stream
// outside 0 .. streams - 1, or two name the same), or nullopt when they can.
std::optional<std::string> streams_problem(const std::vector<AgentInput>& inputs, int streams);

}  // namespace prospec::agent
