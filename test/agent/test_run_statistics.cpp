// RunStatistics: evaluation means per mode, the protocol's headline figure, the CSV row.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "prospec/agent/run_statistics.h"

namespace prospec::agent {
namespace {

std::string fresh_csv(const std::string& name) {
  auto path = std::filesystem::temp_directory_path() / ("prospec_run_statistics_" + name);
  std::filesystem::remove(path);
  return path.string();
}

TEST(RunStatistics, AnEvaluationsMeansPerModeAppearWhenItsLastEpisodeEnds) {
  RunStatistics s(fresh_csv("eval.csv"), /*protocol_plans=*/false);
  ImaginationErrors none;
  none.probe = NAN;
  EXPECT_TRUE(std::isnan(s.report(0, none, false).eval_return));
  s.evaluation_episode(false, 10, false);
  s.evaluation_episode(false, 20, false);
  s.evaluation_episode(true, 40, false);
  EXPECT_TRUE(std::isnan(s.report(0, none, false).eval_return));  // not finished yet
  s.evaluation_episode(true, 50, true);
  auto r = s.report(0, none, false);
  EXPECT_FLOAT_EQ(r.eval_return_policy, 15);
  EXPECT_FLOAT_EQ(r.eval_return_planner, 45);
  EXPECT_FLOAT_EQ(r.eval_return, 15);  // the protocol's mode: the policy mean
  EXPECT_EQ(s.evaluation_returns(), (std::vector<double>{10, 20, 40, 50}));
  RunStatistics planning(fresh_csv("eval_planning.csv"), true);
  planning.evaluation_episode(true, 7, false);
  planning.evaluation_episode(false, 3, true);
  EXPECT_FLOAT_EQ(planning.report(0, none, false).eval_return, 7);
}

TEST(RunStatistics, TheLastEvaluationReturnIsTheFinishedEvaluationsMeanNotItsLastEpisode) {
  RunStatistics s(fresh_csv("last_eval.csv"), /*protocol_plans=*/false);
  EXPECT_TRUE(std::isnan(s.last_evaluation_return()));
  s.evaluation_episode(false, 10, false);
  s.evaluation_episode(false, 30, false);
  EXPECT_TRUE(std::isnan(s.last_evaluation_return()));  // not finished yet
  s.evaluation_episode(true, 90, true);
  EXPECT_DOUBLE_EQ(s.last_evaluation_return(), 20);  // the policy's mean, not the planner's 90
  s.evaluation_episode(false, 100, false);           // the next one, unfinished
  EXPECT_DOUBLE_EQ(s.last_evaluation_return(), 20);
}

// A resume or a load: the last evaluation is eval.csv's last row kept, or none (NaN).
TEST(RunStatistics, TheLastEvaluationCanBeSetFromARowKeptOrCleared) {
  RunStatistics s(fresh_csv("set_last_eval.csv"), /*protocol_plans=*/false);
  core::EvaluationRow row;
  row.protocol = core::ReturnSummary::of({40, 60});
  row.policy = row.protocol;
  row.planner = core::ReturnSummary::of({70});
  s.set_last_evaluation(row);
  EXPECT_DOUBLE_EQ(s.last_evaluation_return(), 50);
  ImaginationErrors none;
  none.probe = NAN;
  const auto r = s.report(0, none, false);
  EXPECT_FLOAT_EQ(r.eval_return_policy, 50);
  EXPECT_FLOAT_EQ(r.eval_return_planner, 70);
  s.set_last_evaluation(std::nullopt);
  EXPECT_TRUE(std::isnan(s.last_evaluation_return()));
  EXPECT_TRUE(std::isnan(s.report(0, none, false).eval_return_planner));
}

TEST(RunStatistics, TheLastEpisodeReturnsTheEvaluationsRow) {
  RunStatistics s(fresh_csv("row_eval.csv"), /*protocol_plans=*/false);
  EXPECT_FALSE(s.evaluation_episode(false, 10, false));
  EXPECT_FALSE(s.evaluation_episode(false, 30, false));
  EXPECT_FALSE(s.evaluation_episode(true, 40, false));
  auto row = s.evaluation_episode(true, 60, true);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->episodes, 2);
  EXPECT_DOUBLE_EQ(row->policy.mean, 20);
  EXPECT_DOUBLE_EQ(row->policy.sd, 10);  // over the 2 episodes: |10 - 20| = |30 - 20| = 10
  EXPECT_DOUBLE_EQ(row->policy.lo, 10);
  EXPECT_DOUBLE_EQ(row->policy.hi, 30);
  EXPECT_DOUBLE_EQ(row->planner.mean, 50);
  EXPECT_DOUBLE_EQ(row->protocol.mean, 20);  // the protocol's mode: the policy mean
  // The next evaluation starts empty.
  row = s.evaluation_episode(false, 5, true);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->episodes, 1);
  EXPECT_DOUBLE_EQ(row->policy.mean, 5);
  EXPECT_TRUE(std::isnan(row->planner.mean));
}

TEST(RunStatistics, AnAbandonedEvaluationsReturnsDoNotCountInTheNext) {
  RunStatistics s(fresh_csv("abandoned.csv"), false);
  s.evaluation_episode(false, 1000, false);  // then a checkpoint is loaded
  s.abandon_evaluation();
  auto row = s.evaluation_episode(false, 10, true);
  ASSERT_TRUE(row);
  EXPECT_EQ(row->episodes, 1);
  EXPECT_DOUBLE_EQ(row->policy.mean, 10);
}

TEST(RunStatistics, TheCsvRowCarriesTheImaginationErrors) {
  const auto path = fresh_csv("row.csv");
  {
    RunStatistics s(path, false);
    s.set_steps(10, 20, 1.5);
    s.training_episode(3.5);
    s.learner_update({{"critic_loss", 0.25}}, 0.125);
    ImaginationErrors e;
    e.position = {0.5f, 1.5f};
    e.model_latent = {0.25f, 0.75f};
    e.still_latent = {1.f, 2.f};
    e.probe = 0.0625f;
    e.checks = 4;
    auto r = s.report(5, e, true);
    EXPECT_EQ(r.env_steps, 20u);
    EXPECT_DOUBLE_EQ(r.sim_time, 1.5);  // the stamp that came with the counters
    EXPECT_FLOAT_EQ(r.critic_loss, 0.25f);
    EXPECT_FLOAT_EQ(r.probe_loss, 0.125f);
    EXPECT_FLOAT_EQ(r.episode_return, 3.5f);
  }
  std::ifstream in(path);
  std::string header, row;
  std::getline(in, header);
  std::getline(in, row);
  EXPECT_NE(header.find("imagined_position_error,model_latent_error,still_latent_error,"
                        "probe_heldout_error,imagination_checks"),
            std::string::npos);
  EXPECT_NE(row.find(",0.5;1.5,0.25;0.75,1;2,0.0625,4"), std::string::npos) << row;
}

}  // namespace
}  // namespace prospec::agent
