// The agent spec of the core tests' toy tasks: two actions in [-1, 1], observed as a state
// vector of state_dim values, or (state_dim = 0) as pixels of the config's image size.
#pragma once

#include <cstdint>

#include "prospec/core/sac_learner.h"

namespace prospec::core {

inline AgentSpec toy_agent_spec(int64_t state_dim) {
  AgentSpec s;
  s.task = "toy";
  s.state_dim = state_dim;
  s.action_dim = 2;
  s.action_low = {-1, -1};
  s.action_high = {1, 1};
  return s;
}

}  // namespace prospec::core
