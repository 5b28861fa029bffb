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

CandidatePick parse_candidate_pick(const std::string& name) {
  if (name == "best") return CandidatePick::kBest;
  if (name == "random") return CandidatePick::kRandom;
  throw std::invalid_argument("planner pick must be 'best' or 'random', got '" + name + "'");
}

int64_t pick_candidate(const float* cq, int64_t k, CandidatePick pick, OptionalGenerator gen) {
  if (pick == CandidatePick::kRandom) {
    return torch::randint(0, k, {1}, gen, torch::kInt64).item<int64_t>();
  }
  int64_t best = 0;
  for (int64_t i = 1; i < k; ++i) {
    if (std::isnan(cq[best])) break;
    if (std::isnan(cq[i]) || cq[i] > cq[best]) best = i;
  }
  return best;
}

ProspectivePlanner::ProspectivePlanner(int k, int horizon, double discount, RolloutPolicy rollout,
                                       double temperature, CandidatePick pick)
    : k_(k),
      horizon_(horizon),
      discount_(discount),
      rollout_(rollout),
      temperature_(temperature),
      pick_(pick) {
  check_params(k, horizon);
  if (!(discount > 0 && discount <= 1)) {
    throw std::invalid_argument("ProspectivePlanner: discount must be in (0, 1], got " +
                                std::to_string(discount));
  }
  if (!(temperature >= 0 && std::isfinite(temperature))) {
    throw std::invalid_argument("ProspectivePlanner: temperature must be finite and >= 0, got " +
                                std::to_string(temperature));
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
  return std::move(plan_batch(z, actor, critic, dynamics, deterministic, gen).front());
}

std::vector<PlanResult> ProspectivePlanner::plan_batch(const torch::Tensor& z, ActorImpl& actor,
                                                       CriticImpl& critic, LatentDynamics& dynamics,
                                                       bool deterministic,
                                                       OptionalGenerator gen) const {
  if (!z.defined() || z.dim() != 2 || z.size(0) < 1 || z.size(1) != dynamics.latent_dim()) {
    throw std::invalid_argument("ProspectivePlanner::plan_batch: z must be [N, " +
                                std::to_string(dynamics.latent_dim()) + "]");
  }
  torch::NoGradGuard no_grad;  // planning trains nothing
  const int64_t n = z.size(0), k = k_, dim = z.size(1);
  const auto candidates = z.repeat_interleave(k, 0);  // [N k, D], stream-major

  // First actions (eq. 32): k draws from pi(z_t) per stream, the std scaled by the temperature.
  // In evaluation candidate 0 is the policy mean, so k = 1 is exactly the deterministic policy.
  torch::Tensor first;
  if (deterministic) {
    first = actor.mean_action(z).unsqueeze(1);  // [N, 1, A]
    if (k > 1) {
      auto drawn = actor.sample(z.repeat_interleave(k - 1, 0), gen, temperature_).action;
      first = torch::cat({first, drawn.reshape({n, k - 1, -1})}, 1);
    }
    first = first.reshape({n * k, -1});
  } else {
    first = actor.sample(candidates, gen, temperature_).action;
  }

  // Imagined steps j = 1..t through the dynamics; the policy picks a_j at each imagined z_j.
  std::vector<torch::Tensor> latents{candidates};
  std::vector<torch::Tensor> actions{first};
  for (int j = 1; j <= horizon_; ++j) {
    latents.push_back(dynamics.forward(latents.back(), actions.back()));
    actions.push_back(rollout_ == RolloutPolicy::kMean ? actor.mean_action(latents.back())
                                                       : actor.sample(latents.back(), gen).action);
  }
  const auto all_latents = torch::stack(latents, 1);  // [N k, t+1, D]
  const auto all_actions = torch::stack(actions, 1);  // [N k, t+1, A]

  // CQ_i = sum_j gamma^j min(Q1, Q2)(z_j, a_j): one critic call over all N k (t+1) pairs.
  const int64_t steps = horizon_ + 1;
  const auto q = critic
                     .min_q(all_latents.reshape({n * k * steps, dim}),
                            all_actions.reshape({n * k * steps, -1}))
                     .reshape({n, k, steps});
  const auto cq = (q * discounts(discount_, horizon_, q).view({1, 1, steps})).sum(2);  // [N, k]
  const auto scores = cq.to(torch::kCPU, torch::kFloat32).contiguous();
  std::vector<PlanResult> results(n);
  for (int64_t i = 0; i < n; ++i) {
    auto& r = results[i];
    r.latents = all_latents.narrow(0, i * k, k);
    r.actions = all_actions.narrow(0, i * k, k);
    r.cq = cq[i];
    r.best = pick_candidate(scores.data_ptr<float>() + i * k, k, pick_, gen);
    r.action = r.actions.select(0, r.best).select(0, 0).clone();
  }
  return results;
}

}  // namespace prospec::core
