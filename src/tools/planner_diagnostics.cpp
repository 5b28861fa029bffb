#include "planner_diagnostics.h"

#include <cmath>
#include <limits>

namespace prospec::tools {

void PlannerDiagnostics::add(const std::string& key, double value) {
  sums_[key] += value;
  ++counts_[key];
}

void PlannerDiagnostics::record_plan(const core::PlanResult& plan) {
  torch::NoGradGuard no_grad;
  const auto cq = plan.cq.to(torch::kCPU, torch::kFloat64);
  add("override_fraction", plan.best != 0 ? 1.0 : 0.0);
  add("cq_spread", (cq.max() - cq.min()).item<double>());
  const auto first = plan.actions.select(1, 0).to(torch::kCPU, torch::kFloat64);  // [k, A]
  add("action_change", (first[plan.best] - first[0]).norm().item<double>());
  pending_.reset();
  if (plan.latents.size(1) > 1) {  // t >= 1: an imagined next latent and its action exist
    pending_ = Pending{plan.latents[plan.best].narrow(0, 1, 1).clone(),
                       plan.actions[plan.best].narrow(0, 1, 1).clone()};
  }
}

void PlannerDiagnostics::record_outcome(core::Agent& agent) {
  if (!pending_) return;
  torch::NoGradGuard no_grad;
  const auto real = agent.latent_now().unsqueeze(0);  // [1, D]
  const auto imagined = pending_->imagined_next.to(real.device());
  add("latent_mse", (imagined - real).pow(2).mean().item<double>());
  // The learner's critic: prospec_train syncs the acting copy after every update, so it is the
  // critic the plan was scored with, up to the one update made since.
  auto& critic = *agent.learner().critic();
  const auto action = pending_->next_action.to(real.device());
  add("q_error",
      (critic.min_q(imagined, action) - critic.min_q(real, action)).abs().item<double>());
  pending_.reset();
}

std::map<std::string, double> PlannerDiagnostics::take() {
  std::map<std::string, double> out;
  for (const char* key :
       {"override_fraction", "cq_spread", "action_change", "latent_mse", "q_error"}) {
    const auto n = counts_[key];
    out[std::string("planner_") + key] =
        n > 0 ? sums_[key] / n : std::numeric_limits<double>::quiet_NaN();
  }
  sums_.clear();
  counts_.clear();
  return out;
}

}  // namespace prospec::tools
