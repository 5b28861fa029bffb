// The ProSpec factory: builds the dynamics, the objective and the planner from ProSpecConfig.

#include "prospec/core/prospec_factory.h"

#include <torch/torch.h>

#include <memory>

#include "prospec/core/flow_dynamics.h"
#include "prospec/core/mlp_dynamics.h"
#include "prospec/core/prospec_objective.h"

namespace prospec::core {

std::shared_ptr<LatentDynamics> make_latent_dynamics(const ProSpecConfig& config,
                                                     int64_t latent_dim, int64_t action_dim) {
  validate(config);
  if (config.dynamics == "mlp") {
    return std::make_shared<MlpDynamics>(latent_dim, action_dim, config.dynamics_hidden);
  }
  return std::make_shared<FlowDynamics>(latent_dim, action_dim, config.dynamics_hidden,
                                        config.flow_scale_bound);
}

std::unique_ptr<AuxiliaryObjective> make_prospec_objective(const ProSpecConfig& config,
                                                           std::shared_ptr<LatentDynamics> dynamics,
                                                           int64_t latent_dim, int64_t action_dim,
                                                           uint64_t seed) {
  if (!config.prediction_loss && !config.cycle_loss) return nullptr;
  return std::make_unique<ProSpecObjective>(config, std::move(dynamics), latent_dim, action_dim,
                                            seed);
}

ProspectivePlanner make_prospective_planner(const ProSpecConfig& config, double discount) {
  validate(config);
  return ProspectivePlanner(config.planner_candidates, config.planner_horizon, discount,
                            parse_rollout_policy(config.planner_rollout_policy),
                            config.planner_candidate_temperature,
                            parse_candidate_pick(config.planner_pick));
}

}  // namespace prospec::core
