// Milestone and EvaluationSchedule: when evaluations run (env steps) and in which mode.
#include <gtest/gtest.h>

#include <limits>
#include <vector>

#include "prospec/agent/evaluation_schedule.h"

namespace prospec::agent {
namespace {

TEST(Milestone, FiresOncePerMultipleAndSkipsThosePassedWhileAway) {
  Milestone m(1000, 0);
  EXPECT_FALSE(m.reached(999));
  EXPECT_TRUE(m.reached(1000));
  EXPECT_FALSE(m.reached(1500));
  EXPECT_TRUE(m.reached(3200));  // 2000 and 3000 passed in one step: one event
  EXPECT_FALSE(m.reached(3999));
  EXPECT_TRUE(m.reached(4000));
  m.restart(4500);  // e.g. a resumed checkpoint: the next is 5000, not 4500 again
  EXPECT_FALSE(m.reached(4999));
  EXPECT_TRUE(m.reached(5000));
}

TEST(Milestone, NeverWithoutAPeriod) {
  Milestone m(0, 0);
  EXPECT_FALSE(m.reached(std::numeric_limits<int64_t>::max() - 1));
}

std::vector<EpisodeMode> next_episodes(EvaluationSchedule& s, int n) {
  std::vector<EpisodeMode> modes;
  for (int i = 0; i < n; ++i) modes.push_back(s.next_episode());
  return modes;
}

TEST(EvaluationSchedule, TheProtocolsModeFirstThenTheOtherWithThePlanner) {
  EvaluationSchedule s(1000, 2, /*protocol_plans=*/false, /*planner_enabled=*/true, 0);
  EXPECT_FALSE(s.next_episode().evaluation);
  s.on_training_step(999);
  EXPECT_FALSE(s.evaluation_pending());
  s.on_training_step(1000);
  EXPECT_TRUE(s.evaluation_pending());
  auto modes = next_episodes(s, 5);
  ASSERT_TRUE(modes[0].evaluation && modes[1].evaluation && modes[2].evaluation &&
              modes[3].evaluation);
  EXPECT_FALSE(modes[0].with_planner);  // the paper's protocol: policy mean
  EXPECT_FALSE(modes[1].with_planner);
  EXPECT_TRUE(modes[2].with_planner);
  EXPECT_TRUE(modes[3].with_planner);
  EXPECT_FALSE(modes[4].evaluation);  // back to training
  EXPECT_FALSE(s.evaluation_pending());
}

TEST(EvaluationSchedule, PlannerProtocolAndNoPlanner) {
  EvaluationSchedule planning(500, 1, true, true, 0);
  planning.on_training_step(500);
  auto modes = next_episodes(planning, 2);
  EXPECT_TRUE(modes[0].with_planner);
  EXPECT_FALSE(modes[1].with_planner);
  EvaluationSchedule plain(500, 3, false, false, 0);
  plain.on_training_step(500);
  modes = next_episodes(plain, 4);
  EXPECT_TRUE(modes[2].evaluation);
  EXPECT_FALSE(modes[3].evaluation);  // one mode only: 3 episodes
}

TEST(EvaluationSchedule, RestartDropsARunningEvaluationAndCountsFromTheLoadedStep) {
  EvaluationSchedule s(1000, 2, false, true, 0);
  s.on_training_step(1000);
  s.next_episode();
  s.restart(2500);
  EXPECT_FALSE(s.evaluation_pending());
  EXPECT_FALSE(s.next_episode().evaluation);
  s.on_training_step(2999);
  EXPECT_FALSE(s.evaluation_pending());
  s.on_training_step(3000);
  EXPECT_TRUE(s.evaluation_pending());
}

// A new period set live (dynamic_reconfigure's eval_every_env_steps): the next evaluation at its
// first multiple after now; the one in progress runs to its end.
TEST(EvaluationSchedule, ANewPeriodCountsFromNowAndLetsTheRunningEvaluationEnd) {
  EvaluationSchedule s(1000, 1, false, false, 0);
  s.on_training_step(1000);
  ASSERT_TRUE(s.evaluation_pending());
  s.set_every(300, 1200);
  EXPECT_TRUE(s.evaluation_pending()) << "the running evaluation was dropped";
  EXPECT_TRUE(s.next_episode().evaluation);
  s.on_training_step(1499);
  EXPECT_FALSE(s.evaluation_pending()) << "the old period's milestone is gone";
  s.on_training_step(1500);
  EXPECT_TRUE(s.evaluation_pending()) << "1500: the first multiple of 300 after 1200";
  s.next_episode();
  s.on_training_step(1799);
  EXPECT_FALSE(s.evaluation_pending());
  s.on_training_step(1800);
  EXPECT_TRUE(s.evaluation_pending());
}

TEST(EvaluationSchedule, AnAbandonedEvaluationEpisodeRunsAgain) {
  EvaluationSchedule s(1000, 1, false, true, 0);
  s.on_training_step(1000);
  const auto policy = s.next_episode(), planner = s.next_episode();
  ASSERT_TRUE(policy.evaluation && planner.evaluation && planner.with_planner);
  EXPECT_FALSE(s.evaluation_pending());
  s.retry(planner);  // its simulator left mid-episode
  EXPECT_TRUE(s.evaluation_pending());
  const auto again = s.next_episode();
  EXPECT_TRUE(again.evaluation && again.with_planner);
  s.retry(EpisodeMode{});  // a training episode is not run again
  EXPECT_FALSE(s.evaluation_pending());
}

}  // namespace
}  // namespace prospec::agent
