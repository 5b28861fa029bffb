// What the prospective planner's choice is worth, measured in the simulator itself (issue 10,
// "find out why planning does not help"). For one planned step it scores every candidate three
// ways, all with the agent's critic:
//   imagined CQ  eq. 32 over the candidate's imagined latents z_hat_0..t (what the planner ranked);
//   real CQ      eq. 32 over the latents of the observations that the same actions a_0..a_t
//                really lead to, the simulator restored to this step's physics state: the
//                ranking a perfect dynamics model would give with this critic;
//   value        the discounted return of a_0 followed by the policy for value_steps agent
//                steps in the restored simulator, plus gamma^value_steps minQ where it stops,
//                averaged over value_rollouts rollouts: what the candidate's first action (the
//                one executed) is worth. The policy samples its actions, as the critic's Q
//                assumes (sampled: true), or takes its mean (one rollout then says it all).
//                The walker's physics is deterministic but chaotic, so one mean-policy rollout
//                tells first actions apart by where the chaos takes them, not by what the
//                policy can expect of them; value_noise (the rollouts' standard error) says how
//                much of value_spread is that.
//   critic Q     minQ(z_0, a_0): the critic alone, what the planner scores at t = 0;
//   real return  the simulator's rewards for a_0..a_{t-1}, discounted, + gamma^t minQ(z_t, a_t)
//                on the real latent: the score of a planner with a perfect reward and dynamics
//                model that sums rewards and bootstraps once (TD-MPC's) instead of eq. 32's
//                sum of Q-values;
//   mean distance  how far the candidate's first action is from the policy mean (L2): whether
//                the pick explores as much as the policy sample ProSpec-NP would execute.
//   latent MSE   per horizon step, the imagined latent against the real one, beside the MSE of
//                predicting that nothing changes (z_0 against the real one);
//   position     per horizon step, with a fitted probe (position_check.h): the distance of the
//                body's imagined position from the real one, and of the real latents' decoding.
// The restored simulator is a second Environment (the probe) and the agent sees it as its own
// stream (evaluation calls only: nothing is recorded, nothing trains).
#pragma once

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "candidate_scores.h"
#include "position_check.h"
#include "prospec/core/agent.h"
#include "prospec/sim/environment.h"

namespace prospec::tools {

// The world position now of the simulator's first body (the task's main one, whose positions
// TimeStep::body_positions[0] reports); zeros when the task names no bodies.
Point3 body_position(const sim::Environment& env);

class PlannerCheck {
 public:
  struct Options {
    int value_steps = 100;   // agent steps of each value rollout
    int value_rollouts = 4;  // rollouts averaged per candidate (1 with sampled = false)
    bool sampled = true;     // the policy samples its actions in the rollouts
    int probe_stream = 1;    // an agent stream the caller does not use
  };
  // probe: an Environment of the agent's task, state observations. Throws
  // std::invalid_argument for value_steps or value_rollouts < 1, several rollouts of the mean
  // policy (they would all be the same), or an agent without planner.
  PlannerCheck(core::Agent& agent, sim::Environment& probe, const Options& options);

  // plan: the planner's result for the observation `observation`, whose simulator state is
  // `physics_state` (Environment::physics_state()). With a fitted `positions`, the scores carry
  // the imagined position error too.
  CandidateScores score(const core::PlanResult& plan, const std::vector<double>& physics_state,
                        const std::vector<float>& observation, PositionCheck* positions = nullptr);

 private:
  // Restores the probe to `physics_state` and starts the probe stream there; returns the largest
  // difference between the probe's observation and `observation`.
  double restore(const std::vector<double>& physics_state, const std::vector<float>& observation);
  double min_q(const torch::Tensor& z, const torch::Tensor& action);  // z [D], action [A]
  // What a_0..a_{t-1} (of actions [t+1, A]) really lead to from the restored state: the latents
  // of the observations, z_0 first, and the rewards on the way; fewer than t+1 latents where
  // the task ended or went unstable (complete: false); the probe body's position at each.
  struct RealRollout {
    std::vector<torch::Tensor> latents;
    std::vector<Point3> positions;
    std::vector<double> rewards;
    bool complete = false;
  };
  RealRollout real_rollout(const torch::Tensor& actions);
  double value(const torch::Tensor& first_action);  // one rollout, a_0 [A]

  core::Agent& agent_;
  sim::Environment& probe_;
  Options options_;
  double planner_discount_, discount_;
};

}  // namespace prospec::tools
