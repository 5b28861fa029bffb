// How many learner updates a run owes after `agent_steps` stored transitions: updates_per_step
// per agent step from the first update step on (Config::first_update_agent_steps). One rule for
// the trainer (core::Agent::update) and the node's learner (agent::LearnerSchedule). No torch.
#pragma once

#include <cstdint>

namespace prospec::core {

inline int64_t updates_due(int64_t agent_steps, int64_t first_update_agent_steps,
                           int64_t updates_per_step) {
  if (agent_steps < first_update_agent_steps) return 0;
  return (agent_steps - first_update_agent_steps + 1) * updates_per_step;
}

}  // namespace prospec::core
