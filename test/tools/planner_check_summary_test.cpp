// PlannerCheckSummary and spearman() on scores whose answers are worked out by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <utility>
#include <vector>

#include "planner_check_summary.h"

namespace prospec::tools {
namespace {

// Scores with the fields every test sets, in CandidateScores' order; the rest stay empty.
CandidateScores scores(std::vector<double> imagined_cq, std::vector<double> real_cq,
                       std::vector<double> value, double value_noise, int64_t chosen,
                       double planner_cq_error, double restore_error,
                       std::vector<double> mean_distance) {
  CandidateScores s;
  s.imagined_cq = std::move(imagined_cq);
  s.real_cq = std::move(real_cq);
  s.value = std::move(value);
  s.value_noise = value_noise;
  s.chosen = chosen;
  s.planner_cq_error = planner_cq_error;
  s.restore_error = restore_error;
  s.mean_distance = std::move(mean_distance);
  return s;
}

std::map<std::string, double> as_map(const PlannerCheckSummary& s) {
  std::map<std::string, double> m;
  for (const auto& [k, v] : s.fields()) m[k] = v;
  return m;
}

TEST(Spearman, OrderTiesAndConstants) {
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3}, {10, 20, 30}), 1.0);
  EXPECT_DOUBLE_EQ(spearman({1, 2, 3}, {5, -1, -7}), -1.0);
  // Ranks 1.5, 1.5, 3 against 1, 2, 3: 1.5 / sqrt(1.5 * 2).
  EXPECT_NEAR(spearman({4, 4, 9}, {0, 1, 2}), 1.5 / std::sqrt(3.0), 1e-12);
  EXPECT_TRUE(std::isnan(spearman({2, 2, 2}, {0, 1, 2})));
  EXPECT_TRUE(std::isnan(spearman({1}, {1})));
  EXPECT_TRUE(std::isnan(spearman({1, 2}, {1, 2, 3})));
}

TEST(PlannerCheckSummary, MeansOverSteps) {
  PlannerCheckSummary s;
  // Step 1: the planner picks candidate 2, which real CQ and value also rank best.
  s.add(scores({1, 2, 3}, {0.1, 0.2, 0.3}, {10, 20, 30}, 0.5, 2, 1e-6, 0, {1, 2, 0.5}));
  // Step 2: it picks candidate 0; real CQ ranks candidate 1 best; candidate 2 has the best value.
  s.add(scores({3, 2, 1}, {1, 3, 2}, {5, 6, 10}, 1.5, 0, 0, 2e-9, {2, 1, 0}));
  const auto m = as_map(s);
  EXPECT_EQ(s.steps(), 2);
  EXPECT_DOUBLE_EQ(m.at("agree_real"), 0.5);
  EXPECT_DOUBLE_EQ(m.at("agree_value"), 0.5);
  EXPECT_DOUBLE_EQ(m.at("real_agree_value"), 0.5);
  // Gains: step 1 30 - 20 = 10; step 2 5 - 7 = -2 -> mean 4, standard error |10 - (-2)| / 2 = 6.
  EXPECT_DOUBLE_EQ(m.at("gain"), 4.0);
  EXPECT_NEAR(m.at("gain_se"), 6.0, 1e-12);
  EXPECT_DOUBLE_EQ(m.at("gain_vs_first"), ((30.0 - 10.0) + 0.0) / 2);
  EXPECT_DOUBLE_EQ(m.at("gain_real"), (10.0 + (6.0 - 7.0)) / 2);
  EXPECT_DOUBLE_EQ(m.at("gain_oracle"), (10.0 + 3.0) / 2);
  EXPECT_DOUBLE_EQ(m.at("value_spread"), (20.0 + 5.0) / 2);
  EXPECT_DOUBLE_EQ(m.at("value_noise"), 1.0);
  // Step 2's ranks: imagined 3, 2, 1; real 1, 3, 2 -> -0.5; value 1, 2, 3 -> -1.
  EXPECT_DOUBLE_EQ(m.at("rank_real"), (1.0 - 0.5) / 2);
  EXPECT_DOUBLE_EQ(m.at("rank_value"), 0.0);
  EXPECT_DOUBLE_EQ(m.at("real_rank_value"), (1.0 + 0.5) / 2);
  // The pick's distance from the mean over the candidates': 0.5 / (3.5 / 3), then 2 / 1.
  EXPECT_DOUBLE_EQ(m.at("pick_distance"), (0.5 / (3.5 / 3) + 2.0) / 2);
  EXPECT_DOUBLE_EQ(m.at("planner_cq_error"), 1e-6);
  EXPECT_DOUBLE_EQ(m.at("restore_error"), 2e-9);
}

TEST(PlannerCheckSummary, ImaginationErrorsPerHorizonStep) {
  PlannerCheckSummary s;
  CandidateScores a = scores({1, 2}, {1, 2}, {1, 2}, 0, 1, 0, 0, {1, 1});
  a.latent_mse = {0.1, 0.4};
  a.still_mse = {0.2, 0.3};
  a.position_error = {0.2, 0.5};
  a.probe_position_error = {0.05, 0.1};
  a.probe_mse = 0.01;
  // No candidate got two steps far in the simulator: left out at h = 2.
  CandidateScores b = a;
  b.latent_mse = {0.3, NAN};
  b.still_mse = {0.4, NAN};
  b.position_error = {0.4, NAN};
  b.probe_position_error = {0.07, NAN};
  b.probe_mse = 0.03;
  s.add(a);
  s.add(b);
  const auto m = as_map(s);
  EXPECT_DOUBLE_EQ(m.at("latent_mse_h1"), 0.2);
  EXPECT_DOUBLE_EQ(m.at("still_mse_h1"), 0.3);
  EXPECT_DOUBLE_EQ(m.at("latent_mse_h2"), 0.4);
  EXPECT_DOUBLE_EQ(m.at("still_mse_h2"), 0.3);
  EXPECT_DOUBLE_EQ(m.at("position_error_h1"), 0.3);
  EXPECT_DOUBLE_EQ(m.at("position_error_h2"), 0.5);
  EXPECT_DOUBLE_EQ(m.at("probe_position_error_h1"), 0.06);
  EXPECT_DOUBLE_EQ(m.at("probe_position_error_h2"), 0.1);
  EXPECT_DOUBLE_EQ(m.at("probe_mse"), 0.02);
  EXPECT_FALSE(m.count("latent_mse_h3"));
  EXPECT_FALSE(m.count("position_error_h3"));
}

TEST(PlannerCheckSummary, ConstantScoresLeaveCorrelationsOut) {
  PlannerCheckSummary s;
  // k = 2, imagined CQ tied, one rollout.
  s.add(scores({1, 1}, {1, 1}, {2, 4}, NAN, 0, 0, 0, {}));
  const auto m = as_map(s);
  EXPECT_TRUE(std::isnan(m.at("rank_real")));
  EXPECT_TRUE(std::isnan(m.at("value_noise")));
  EXPECT_TRUE(std::isnan(m.at("gain_se")));  // one step: no standard error
  EXPECT_DOUBLE_EQ(m.at("gain"), 2.0 - 3.0);
  EXPECT_TRUE(std::isnan(m.at("pick_distance")));  // no distances given
}

TEST(PlannerCheckSummary, TheCriticAloneAndTheRealReturnPickOnTheSameCandidates) {
  PlannerCheckSummary s;
  CandidateScores a = scores({1, 2, 3}, {1, 2, 3}, {10, 20, 60}, 0, 2, 0, 0, {1, 1, 1});
  a.critic_q = {5, 4, 3};     // the critic alone picks candidate 0: 10 - 30 = -20
  a.real_return = {0, 9, 1};  // the real return picks candidate 1: 20 - 30 = -10
  CandidateScores b = a;
  b.critic_q = {1, 2, 3};  // both pick candidate 2: 60 - 30 = 30
  b.real_return = {1, 2, 3};
  s.add(a);
  s.add(b);
  const auto m = as_map(s);
  EXPECT_DOUBLE_EQ(m.at("gain_critic"), (-20.0 + 30.0) / 2);
  EXPECT_DOUBLE_EQ(m.at("gain_real_return"), (-10.0 + 30.0) / 2);
  EXPECT_DOUBLE_EQ(m.at("gain"), 30.0);  // the planner's pick, candidate 2, both times
  // Paired against the critic's pick: 60 - 10, then 60 - 60; 20 - 10, then 60 - 60.
  EXPECT_DOUBLE_EQ(m.at("planner_over_critic"), 25.0);
  EXPECT_DOUBLE_EQ(m.at("real_return_over_critic"), 5.0);
  // Ranks against value 1, 2, 3: critic 3, 2, 1 -> -1, then 1; real return 1, 3, 2 -> 0.5, then 1.
  EXPECT_DOUBLE_EQ(m.at("critic_rank_value"), 0.0);
  EXPECT_DOUBLE_EQ(m.at("real_return_rank_value"), 0.75);
  // Scores without them (older callers) leave the fields out.
  PlannerCheckSummary none;
  none.add(scores({1, 2}, {1, 2}, {1, 2}, 0, 1, 0, 0, {1, 1}));
  EXPECT_FALSE(as_map(none).count("gain_critic"));
  EXPECT_FALSE(as_map(none).count("gain_real_return"));
  EXPECT_FALSE(as_map(none).count("position_error_h1"));  // no probe: no position fields
  EXPECT_FALSE(as_map(none).count("probe_mse"));
}

}  // namespace
}  // namespace prospec::tools
