#pragma once
// The acting copy's post-encoder networks on packed weights (system.fast_acting): the policy
// action and the prospective plan of ProspectivePlanner::plan, computed with FastActor,
// FastCritic and FastFlowStep instead of libtorch modules. The same candidates are scored the
// same way (CQ_i = sum_j gamma^j min(Q1, Q2)(z_j, a_j)), the Gaussian noise is drawn from the
// caller's generator with the same torch::randn calls in the same order, so the generator's
// stream, the chosen candidate and the actions equal the libtorch path's to float rounding
// (tested in fast_acting_test.cpp). The encoder stays libtorch; the latent comes in as a tensor.

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "prospec/core/fast_actor.h"
#include "prospec/core/fast_critic.h"
#include "prospec/core/fast_flow_step.h"
#include "prospec/core/prospective_planner.h"

namespace prospec::core {

class ActorImpl;
class CriticImpl;
class FlowDynamics;

class FastActing {
 public:
  // Packs the networks' current weights (copied: later changes to the modules need another
  // load). `dynamics` may be null (no planning then). Throws std::invalid_argument when the
  // modules' parameters are not the layouts of networks.h / flow_dynamics.h.
  void load(const ActorImpl& actor, const CriticImpl& critic, FlowDynamics* dynamics);

  bool can_plan() const { return has_flow_; }

  // ActorImpl::mean_action(z) (deterministic) or ActorImpl::sample(z, gen).action, one row per
  // stream: z [N, D] -> actions [N, A].
  torch::Tensor policy_actions(const torch::Tensor& z, bool deterministic, at::Generator& gen);

  // ProspectivePlanner::plan(z, actor, critic, dynamics, deterministic, gen) with `planner`'s
  // k, t, discount and rollout policy. Throws std::logic_error unless can_plan(), and
  // std::invalid_argument unless z is [1, D].
  PlanResult plan(const ProspectivePlanner& planner, const torch::Tensor& z, bool deterministic,
                  at::Generator& gen);
  // ProspectivePlanner::plan_batch: one plan per row of z [N, D], the same draws in the same
  // order, every imagined step and the critic over all N k candidates at once.
  std::vector<PlanResult> plan_batch(const ProspectivePlanner& planner, const torch::Tensor& z,
                                     bool deterministic, at::Generator& gen);

 private:
  // Throws std::invalid_argument unless z is [N, D] (`single`: [1, D]).
  void check_latents(const torch::Tensor& z, bool single, const char* who) const;
  // z [N, D] as a contiguous CPU float (kept alive in z_), checked first.
  const float* latents(const torch::Tensor& z, const char* who);

  FastActor actor_;
  FastCritic critic_;
  FastFlowStep flow_;
  bool has_flow_ = false;
  int64_t latent_dim_ = 0, action_dim_ = 0;
  torch::Tensor z_;
  // Per imagined step j, the N k latents [N k, D] and actions [N k, A]; then the critic's rows
  // [N k (t+1), D + A] in candidate-major order and their min-Q.
  std::vector<float> latents_, actions_, critic_input_, q_;
};

}  // namespace prospec::core
