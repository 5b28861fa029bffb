// Means over the planned steps that prospec_planner_check scored (planner_check.h), each with
// its standard error where it is a mean of per-step numbers:
//   agree_real       the imagined CQ's best candidate is the real CQ's (chance: 1/k);
//   agree_value      the planner's pick has the highest value (chance: 1/k);
//   real_agree_value the real CQ's best has the highest value;
//   rank_real, rank_value, real_rank_value   Spearman correlations over the k candidates
//                    (imagined CQ with real CQ, imagined CQ with value, real CQ with value);
//   gain             value of the pick - mean value of the k candidates: what the choice adds to
//                    executing one policy sample (ProSpec-NP's action), in return units;
//   gain_vs_first    value of the pick - value of candidate 0: in evaluation (candidate 0 the
//                    policy mean) what the planner adds to the paper's evaluation protocol;
//   gain_real        as gain, for the real CQ's best (the planner with a perfect dynamics model);
//   gain_critic      as gain, for the best by the critic alone, minQ(z_0, a_0) (the planner at
//                    t = 0, on these candidates);
//   gain_real_return as gain, for the best by the real return (rewards for a_0..a_{t-1} +
//                    gamma^t minQ(z_t, a_t)): a planner with a perfect reward and dynamics model
//                    that sums rewards instead of Q-values;
//   critic_rank_value, real_return_rank_value   Spearman of those two scores with value;
//   planner_over_critic, real_return_over_critic   value of the planner's pick (of the real
//                    return's best) - value of the critic alone's pick, step by step: whether
//                    looking ahead beats the critic on the same candidates (paired, so its
//                    standard error is smaller than the two gains' apart);
//   gain_oracle      best value - mean value (the most any choice among these k can add);
//   value_spread     best value - worst value;
//   value_noise      the standard error of a candidate's value over its rollouts (compare it
//                    with value_spread: how far the values themselves tell candidates apart);
//   pick_distance    the pick's first action's distance from the policy mean over the k
//                    candidates' mean distance: 1 when the pick explores as a policy sample
//                    does, below 1 when the planner prefers actions near the mean;
//   position_error_hN, probe_position_error_hN, probe_mse   with a fitted probe: the imagined
//                    and the real latents' decoded body positions' distances from the real ones
//                    at horizon step N (m), and the probe's decoding MSE (position_check.h);
//   planner_cq_error, restore_error   the largest self-check differences seen.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "candidate_scores.h"

namespace prospec::tools {

class PlannerCheckSummary {
 public:
  void add(const CandidateScores& scores);
  int64_t steps() const { return steps_; }
  // (name, mean) and, for the per-step means, (name_se, standard error), in a fixed order.
  std::vector<std::pair<std::string, double>> fields() const;

 private:
  struct Mean {
    double sum = 0, sum_sq = 0;
    int64_t n = 0;
    void add(double x);
    double mean() const;
    double standard_error() const;
  };
  std::vector<std::pair<std::string, Mean>> means_;
  Mean& mean(const std::string& name);
  int64_t steps_ = 0;
  double planner_cq_error_ = 0, restore_error_ = 0;
};

// Spearman's rank correlation of x and y (average ranks for ties); NaN when either is constant
// or they have fewer than 2 values.
double spearman(const std::vector<double>& x, const std::vector<double>& y);

}  // namespace prospec::tools
