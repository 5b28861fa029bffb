#include "prospec/agent/agent_input.h"

#include <cmath>

namespace prospec::agent {
namespace {

std::string count_problem(const char* what, size_t got, size_t expected) {
  return std::string(what) + " has " + std::to_string(got) + " values, expected " +
         std::to_string(expected);
}

}  // namespace

std::optional<std::string> check_input(const AgentInput& input, const core::TaskDescription& task,
                                       bool need_image) {
  if (need_image) {
    if (input.image_width != task.image_width || input.image_height != task.image_height) {
      return "image is " + std::to_string(input.image_width) + "x" +
             std::to_string(input.image_height) + ", expected " + std::to_string(task.image_width) +
             "x" + std::to_string(task.image_height);
    }
    const size_t bytes = static_cast<size_t>(task.image_width) * task.image_height * 3;
    if (input.image.size() != bytes) return count_problem("image data", input.image.size(), bytes);
  }
  if (input.state.size() != static_cast<size_t>(task.state_dim)) {
    return count_problem("state", input.state.size(), task.state_dim);
  }
  for (float v : input.state) {
    if (!std::isfinite(v)) return std::string("state holds a non-finite value");
  }
  if (input.body_positions.size() != task.body_names.size()) {
    return count_problem("body_positions", input.body_positions.size(), task.body_names.size());
  }
  for (const auto& p : input.body_positions) {
    for (double v : p) {
      if (!std::isfinite(v)) return std::string("body_positions hold a non-finite value");
    }
  }
  if (!std::isfinite(input.discount) || input.discount < 0 || input.discount > 1) {
    return std::string("discount is not in [0, 1]");
  }
  return std::nullopt;
}

std::optional<std::string> reward_problem(const AgentInput& input) {
  if (input.first) return std::nullopt;  // the first reward is meaningless and never used
  if (!std::isfinite(input.reward)) return std::string("reward is not finite");
  return std::nullopt;
}

std::optional<std::string> streams_problem(const std::vector<AgentInput>& inputs, int streams) {
  for (size_t i = 0; i < inputs.size(); ++i) {
    const int s = inputs[i].stream;
    if (s < 0 || s >= streams) {
      return "observation " + std::to_string(inputs[i].seq) + " names stream " + std::to_string(s) +
             ", but the agent has " + std::to_string(streams);
    }
    for (size_t j = 0; j < i; ++j) {
      if (inputs[j].stream == s) return "stream " + std::to_string(s) + " given twice";
    }
  }
  return std::nullopt;
}

}  // namespace prospec::agent
