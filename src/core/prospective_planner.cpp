// ProspectivePlanner (Algorithm 1, eq. 32) and its factory helper.

#include <torch/torch.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "prospec/core/prospec_config.h"
#include "prospec/core/prospective_planner.h"

namespace prospec::core {
namespace {

void check_params(int k, int horizon) {
  if (k < 1 || k > kMaxPlannerCandidates) {
    throw std::invalid_argument("ProspectivePlanner: k (candidates) must be in [1, " +
                                std::to_string(kMaxPlannerCandidates) + "], got " +
                                std::to_string(k));
  }
  if (horizon < 0 || horizon > kMaxPlannerHorizon) {
    throw std::invalid_argument("ProspectivePlanner: horizon must be in [0, " +
                                std::to_string(kMaxPlannerHorizon) + "], got " +
                                std::to_string(horizon));
  }
}

// [gamma^0, ..., gamma^t] on `like`'s device and dtype.
torch::Tensor discounts(double discount, int horizon, const torch::Tensor& like) {
  return torch::pow(torch::full({horizon + 1}, discount, like.options()),
                    torch::arange(horizon + 1, like.options()));
}

}  // namespace

RolloutPolicy parse_rollout_policy(const std::string& name) {
  if (name == "sample") return RolloutPolicy::kSample;
  if (name == "mean") return RolloutPolicy::kMean;
  throw std::invalid_argument("planner rollout policy must be 'sample' or 'mean', got '" + name +
                              "'");
}

ProspectivePlanner::ProspectivePlanner(int k, int horizon, double discount, RolloutPolicy rollout)
    : k_(k), horizon_(horizon), discount_(discount), rollout_(rollout) {
  check_params(k, horizon);
  if (!(discount > 0 && discount <= 1)) {
    throw std::invalid_argument("ProspectivePlanner: discount must be in (0, 1], got " +
                                std::to_string(discount));
  }
}

void ProspectivePlanner::set_params(int k, int horizon) {
  check_params(k, horizon);
  k_ = k;
  horizon_ = horizon;
}

PlanResult ProspectivePlanner::plan(const torch::Tensor& z, ActorImpl& actor, CriticImpl& critic,
                                    LatentDynamics& dynamics, bool deterministic,
                                    OptionalGenerator gen) const {
  if (!z.defined() || z.dim() != 2 || z.size(0) != 1 || z.size(1) != dynamics.latent_dim()) {
    throw std::invalid_argument("ProspectivePlanner::plan: z must be [1, " +
                                std::to_string(dynamics.latent_dim()) + "]");
  }
  torch::NoGradGuard no_grad;  // planning trains nothing
  const int64_t k = k_;

  // First actions (eq. 32): k draws from pi(z_t), all candidates in one batch. In evaluation
  // candidate 0 is the policy mean, so k = 1 is exactly the deterministic policy.
  torch::Tensor first;
  if (deterministic) {
    first = actor.mean_action(z);
    if (k > 1) first = torch::cat({first, actor.sample(z.expand({k - 1, z.size(1)}), gen).action});
  } else {
    first = actor.sample(z.expand({k, z.size(1)}), gen).action;
  }

  // Imagined steps j = 1..t through the dynamics; the policy picks a_j at each imagined z_j.
  std::vector<torch::Tensor> latents{z.expand({k, z.size(1)})};
  std::vector<torch::Tensor> actions{first};
  for (int j = 1; j <= horizon_; ++j) {
    latents.push_back(dynamics.forward(latents.back(), actions.back()));
    actions.push_back(rollout_ == RolloutPolicy::kMean ? actor.mean_action(latents.back())
                                                       : actor.sample(latents.back(), gen).action);
  }
  PlanResult result;
  result.latents = torch::stack(latents, 1);  // [k, t+1, D]
  result.actions = torch::stack(actions, 1);  // [k, t+1, A]

  // CQ_i = sum_j gamma^j min(Q1, Q2)(z_j, a_j): one critic call over all k (t+1) pairs.
  const int64_t steps = horizon_ + 1;
  const auto q =
      critic.min_q(result.latents.reshape({k * steps, -1}), result.actions.reshape({k * steps, -1}))
          .reshape({k, steps});
  result.cq = (q * discounts(discount_, horizon_, q).unsqueeze(0)).sum(1);
  result.best = result.cq.argmax().item<int64_t>();
  result.action = result.actions.select(0, result.best).select(0, 0).clone();
  return result;
}

}  // namespace prospec::core
