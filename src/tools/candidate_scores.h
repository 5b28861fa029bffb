// One planned step's candidates as prospec_planner_check scores them (planner_check.h says how).
#pragma once

#include <cmath>
#include <cstdint>
#include <vector>

namespace prospec::tools {

struct CandidateScores {
  std::vector<double> imagined_cq, real_cq, value;  // one per candidate
  double value_noise = 0;  // mean over candidates of their value's standard error (NaN: 1 rollout)
  int64_t chosen = 0;      // the planner's pick
  double planner_cq_error = 0;  // max |planner's CQ - imagined CQ recomputed here| (a self-check)
  double restore_error = 0;     // max |probe observation after restoring - the observation|
  std::vector<double> mean_distance;  // per candidate: |a_0 - the policy mean at z_0| (L2)
  // Per horizon step h = 1..t, means over the candidates that got that far in the simulator:
  // the imagined latent's MSE against the real one (the latent of the observation the same
  // actions led to), and the MSE of "nothing changes" (z_0) against it, the baseline a model
  // must beat to predict anything.
  std::vector<double> latent_mse, still_mse;
  // Two more scores of each candidate, so that a pick by them is compared with the planner's on
  // the same candidates: the critic alone, minQ(z_0, a_0) (the planner at t = 0), and the real
  // return: the rewards the simulator gives for a_0..a_{t-1}, discounted, plus gamma^t
  // minQ(z_t, a_t) on the real latent (TD-MPC's score, a perfect reward and dynamics model).
  std::vector<double> critic_q, real_return;
  // With a fitted probe (position_check.h), per horizon step h = 1..t, means over the
  // candidates that got that far: the imagined track's distance from the body's real position
  // (m), the real latents' decoded track's (the probe's own share), and the decoding's MSE on
  // the real latents (one number). Empty / NaN without a probe.
  std::vector<double> position_error, probe_position_error;
  double probe_mse = NAN;
};

}  // namespace prospec::tools
