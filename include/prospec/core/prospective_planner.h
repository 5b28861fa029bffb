#pragma once
// The prospective mechanism (section 4.2, Algorithm 1, eq. 32): k candidate first actions from
// the policy, each rolled t steps through the latent dynamics with the policy choosing later
// actions, scored by CQ_i = sum_{j=0..t} gamma^j min(Q1, Q2)(z_j, a_j); the first action of the
// best candidate is executed. All candidates go through the networks as one batch.

#include <torch/torch.h>

#include <cstdint>
#include <vector>

#include "prospec/core/latent_dynamics.h"
#include "prospec/core/networks.h"

namespace prospec::core {

enum class RolloutPolicy { kSample, kMean };
enum class CandidatePick { kBest, kRandom };

// "sample" | "mean" -> RolloutPolicy; throws std::invalid_argument otherwise.
RolloutPolicy parse_rollout_policy(const std::string& name);
// "best" | "random" -> CandidatePick (prospec.planner_pick); throws std::invalid_argument.
CandidatePick parse_candidate_pick(const std::string& name);

// The candidate that runs, from the k scores cq[0..k): kBest takes the first maximum, a NaN
// counting as the maximum (torch's argmax); kRandom draws one uniformly from `gen`. The one
// pick of every acting path (ProspectivePlanner, FastActing).
int64_t pick_candidate(const float* cq, int64_t k, CandidatePick pick, OptionalGenerator gen);

struct PlanResult {
  torch::Tensor action;   // [A]: first action of the best candidate (what to execute)
  int64_t best = 0;       // index of the best candidate
  torch::Tensor latents;  // [k, t+1, D]: z_0 (the real latent) and the imagined z_1..z_t
  torch::Tensor actions;  // [k, t+1, A]: a_0 (the candidate) .. a_t
  torch::Tensor cq;       // [k]: cumulative discounted min-Q of each candidate
};

class ProspectivePlanner {
 public:
  // Throws std::invalid_argument for k outside [1, kMaxPlannerCandidates], horizon outside
  // [0, kMaxPlannerHorizon], discount outside (0, 1] or a negative temperature (the
  // candidates' first actions' std scale, prospec.planner_candidate_temperature).
  ProspectivePlanner(int k, int horizon, double discount,
                     RolloutPolicy rollout = RolloutPolicy::kSample, double temperature = 1.0,
                     CandidatePick pick = CandidatePick::kBest);

  // Changes k and t between two actions. Validates first: throws std::invalid_argument and
  // leaves the planner unchanged on bad values.
  void set_params(int k, int horizon);

  int candidates() const { return k_; }
  int horizon() const { return horizon_; }
  double discount() const { return discount_; }
  RolloutPolicy rollout() const { return rollout_; }
  double temperature() const { return temperature_; }
  CandidatePick pick() const { return pick_; }

  // z [1, D] (the encoded current observation). Candidate 0 is the policy mean when
  // `deterministic` (evaluation), otherwise every candidate is a policy sample (its std scaled
  // by the temperature); with k = 1 and temperature 1 the result is exactly the plain policy's
  // action (same draw as actor.sample(z, gen)). Runs
  // under torch::NoGradGuard: it trains nothing. `gen` (CPU generator) drives every draw;
  // without it the global generator is used.
  PlanResult plan(const torch::Tensor& z, ActorImpl& actor, CriticImpl& critic,
                  LatentDynamics& dynamics, bool deterministic, OptionalGenerator gen) const;
  // One plan per row of z [N, D] (N streams), all N k candidates through the networks as one
  // batch; stream n's candidates are rows n k .. n k + k - 1 and its noise is drawn in that
  // order, so N = 1 is plan() exactly.
  std::vector<PlanResult> plan_batch(const torch::Tensor& z, ActorImpl& actor, CriticImpl& critic,
                                     LatentDynamics& dynamics, bool deterministic,
                                     OptionalGenerator gen) const;

 private:
  int k_;
  int horizon_;
  double discount_;
  RolloutPolicy rollout_;
  double temperature_;
  CandidatePick pick_;
};

}  // namespace prospec::core
