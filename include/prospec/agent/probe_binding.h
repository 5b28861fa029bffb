// How the runtime's ImaginationProbe reaches the agent, one part of AgentRuntime: the probe's
// options from the run's config, the runtime's options and the simulator's bodies; the acting
// copy's flow dynamics as the probe's ImagineFn; and a step's real latent as a plain vector.
// Torch stays in the .cpp: ImaginationProbe itself sees only vectors.
#pragma once

#include <memory>
#include <string>

#include "prospec/agent/agent_runtime.h"
#include "prospec/agent/imagination_probe.h"
#include "prospec/core/task_description.h"

namespace prospec::core {
class Agent;
struct ActResult;
}  // namespace prospec::core

namespace prospec::agent {

// The index among the simulator's bodies of the body the probe decodes (`name`; empty: the
// first); std::invalid_argument when the simulator reports none or not that one.
int probe_body_index(const core::TaskDescription& task, const std::string& name);

// The runtime's probe over `agent`'s acting copy, one step-target slot per stream.
std::unique_ptr<ImaginationProbe> make_imagination_probe(const RuntimeOptions& options,
                                                         const core::Config& config,
                                                         const core::TaskDescription& task,
                                                         int streams, core::Agent& agent);

// The step's real latent: the one `result`'s action was chosen from, or (no result: an episode's
// last step; or a result without a latent: initial random actions) the acting encoder's now.
Latent step_latent(core::Agent& agent, const core::ActResult* result);

}  // namespace prospec::agent
