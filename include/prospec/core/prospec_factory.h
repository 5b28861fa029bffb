#pragma once
// Builds the ProSpec components a learner and an agent need from a ProSpecConfig.

#include <cstdint>
#include <memory>

#include "prospec/core/auxiliary_objective.h"
#include "prospec/core/latent_dynamics.h"
#include "prospec/core/prospec_config.h"
#include "prospec/core/prospective_planner.h"

namespace prospec::core {

// FlowDynamics for dynamics == "flow", MlpDynamics for "mlp". Throws std::invalid_argument on
// a config that does not validate or sizes that do not fit (flow needs action_dim < latent_dim).
std::shared_ptr<LatentDynamics> make_latent_dynamics(const ProSpecConfig& config,
                                                     int64_t latent_dim, int64_t action_dim);

// The prediction + cycle-consistency objective (eq. 11 without J_theta) over `dynamics`;
// nullptr when both losses are off. The objective owns the training of the dynamics: its
// parameters() include the dynamics' parameters and save()/load() include its weights. `seed`:
// the run's seed (its random stream: GeneratorRole::kCycleLoss).
std::unique_ptr<AuxiliaryObjective> make_prospec_objective(const ProSpecConfig& config,
                                                           std::shared_ptr<LatentDynamics> dynamics,
                                                           int64_t latent_dim, int64_t action_dim,
                                                           uint64_t seed);

// The planner with k, t and the rollout policy of `config`; `discount` is the SAC gamma.
ProspectivePlanner make_prospective_planner(const ProSpecConfig& config, double discount);

}  // namespace prospec::core
