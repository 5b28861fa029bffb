// The conversions between a run's Config and its in-process simulator that prospec_train and
// prospec_planner_check share: the Environment a config asks for, the AgentSpec of that
// environment, and one TimeStep as the agent's observation.
#pragma once

#include "prospec/core/agent.h"
#include "prospec/core/config.h"
#include "prospec/sim/environment.h"

namespace prospec::tools {

// Task, action repeat, rendering (pixels only), backend, image size, camera and seed of `config`.
sim::EnvironmentOptions environment_options(const core::Config& config);

// The agent's view of the environment, with the bodies' positions as replay extras when
// replay.store_body_positions.
core::AgentSpec agent_spec(const core::TaskDescription& spec, const core::Config& config);

// The frame, the state and (with `extras`) the bodies' world positions of one step.
core::AgentObservation agent_observation(const sim::TimeStep& ts, bool extras);

}  // namespace prospec::tools
