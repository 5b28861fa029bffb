// What the prospective planner does while collecting data, measured per training episode by
// prospec_train (docs/studies/planner_value.md "Why planning helps or not"):
//   override_fraction   planned actions whose best candidate is not candidate 0, i.e. where
//                       the planner replaced the plain policy's own draw (candidate 0 is the
//                       sample ProSpec-NP would have executed);
//   cq_spread           max - min of the k candidates' CQ (how much the critic tells them apart);
//   action_change       L2 distance of the executed first action from candidate 0's;
//   latent_mse          MSE between the best candidate's imagined z_1 and the encoder's latent of
//                       the observation that action really led to (state or pixels);
//   q_error             |minQ(z_hat_1, a_1) - minQ(z_1, a_1)|: the critic's error caused by
//                       scoring an imagined latent instead of the real one, with the same
//                       imagined action a_1; compare it with cq_spread.
#pragma once

#include <torch/torch.h>

#include <map>
#include <optional>
#include <string>

#include "prospec/core/agent.h"

namespace prospec::tools {

class PlannerDiagnostics {
 public:
  // A planned action (training, after the random steps).
  void record_plan(const core::PlanResult& plan);
  // The agent has observed what followed the last recorded plan's action (same episode) and
  // not yet updated: its current observation is compared with the plan's imagined one.
  void record_outcome(core::Agent& agent);
  void end_episode() { pending_.reset(); }
  // Means over the episode (NaN where nothing was measured), then reset.
  std::map<std::string, double> take();

 private:
  struct Pending {
    torch::Tensor imagined_next;  // [1, D]
    torch::Tensor next_action;    // [1, A]
  };
  std::optional<Pending> pending_;
  std::map<std::string, double> sums_;
  std::map<std::string, int64_t> counts_;
  void add(const std::string& key, double value);
};

}  // namespace prospec::tools
