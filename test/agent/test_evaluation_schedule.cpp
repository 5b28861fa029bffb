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

// every, episodes per mode, protocol_plans (the planner's mode first), planner_enabled.
EvaluationSettings settings(int64_t every, int episodes, bool protocol_plans,
                            bool planner_enabled) {
  EvaluationSettings s;
  s.every_env_steps = every;
  s.episodes = episodes;
  s.protocol_plans = protocol_plans;
  s.planner_enabled = planner_enabled;
  return s;
}

// A run whose evaluation at 0 env steps is done (the tests below start from there).
const EvaluationsSoFar kStartEvaluated{0, 0};

std::vector<EpisodeMode> next_episodes(EvaluationSchedule& s, int n) {
  std::vector<EpisodeMode> modes;
  for (int i = 0; i < n; ++i) modes.push_back(s.next_episode());
  return modes;
}

TEST(EvaluationSchedule, TheProtocolsModeFirstThenTheOtherWithThePlanner) {
  EvaluationSchedule s(settings(1000, 2, false, true), kStartEvaluated);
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
  EvaluationSchedule planning(settings(500, 1, true, true), kStartEvaluated);
  planning.on_training_step(500);
  auto modes = next_episodes(planning, 2);
  EXPECT_TRUE(modes[0].with_planner);
  EXPECT_FALSE(modes[1].with_planner);
  EvaluationSchedule plain(settings(500, 3, false, false), kStartEvaluated);
  plain.on_training_step(500);
  modes = next_episodes(plain, 4);
  EXPECT_TRUE(modes[2].evaluation);
  EXPECT_FALSE(modes[3].evaluation);  // one mode only: 3 episodes
}

TEST(EvaluationSchedule, RestartDropsARunningEvaluationAndCountsFromTheLastOne) {
  EvaluationSchedule s(settings(1000, 2, false, true), kStartEvaluated);
  s.on_training_step(1000);
  s.next_episode();
  s.restart({2500, 2000});  // a load of 2500 env steps, evaluated last at 2000
  EXPECT_FALSE(s.evaluation_pending());
  EXPECT_FALSE(s.next_episode().evaluation);
  s.on_training_step(2999);
  EXPECT_FALSE(s.evaluation_pending());
  s.on_training_step(3000);
  EXPECT_TRUE(s.evaluation_pending());
}

TEST(EvaluationSchedule, AFreshRunEvaluatesAtZeroFirstUnlessToldNot) {
  EvaluationSchedule s(settings(1000, 1, false, false), EvaluationsSoFar{0, std::nullopt});
  EXPECT_TRUE(s.evaluation_pending());
  EXPECT_TRUE(s.next_episode().evaluation);
  EXPECT_FALSE(s.next_episode().evaluation);
  s.on_training_step(999);
  EXPECT_FALSE(s.evaluation_pending());
  s.on_training_step(1000);
  EXPECT_TRUE(s.evaluation_pending());
  auto later = settings(1000, 1, false, false);
  later.at_start = false;  // train.evaluate_at_start: false
  EvaluationSchedule first_at_1000(later, EvaluationsSoFar{0, std::nullopt});
  EXPECT_FALSE(first_at_1000.evaluation_pending());
  first_at_1000.on_training_step(1000);
  EXPECT_TRUE(first_at_1000.evaluation_pending());
}

// A checkpoint saved at a multiple before that multiple's evaluation ran (prospec_train saves at
// the episode end and evaluates at the next episode's start; the runtime autosaves at the step):
// the resumed run owes it, once.
TEST(EvaluationSchedule, AResumedRunOwesTheEvaluationAfterItsLastOne) {
  EvaluationSchedule owed(settings(1000, 1, false, false), EvaluationsSoFar{2000, 1000});
  EXPECT_TRUE(owed.evaluation_pending());
  owed.next_episode();
  owed.on_training_step(2999);
  EXPECT_FALSE(owed.evaluation_pending()) << "2000's evaluation is owed once, not again";
  owed.on_training_step(3000);
  EXPECT_TRUE(owed.evaluation_pending());
  EvaluationSchedule done(settings(1000, 1, false, false), EvaluationsSoFar{2000, 2000});
  EXPECT_FALSE(done.evaluation_pending());
  done.on_training_step(2999);
  EXPECT_FALSE(done.evaluation_pending());
  done.on_training_step(3000);
  EXPECT_TRUE(done.evaluation_pending());
  // Stopped far past its last evaluation (one at 1000, the checkpoint at 3500): one owed, then
  // the period's multiples from there.
  EvaluationSchedule behind(settings(1000, 1, false, false), EvaluationsSoFar{3500, 1000});
  EXPECT_TRUE(behind.evaluation_pending());
  behind.next_episode();
  behind.on_training_step(3999);
  EXPECT_FALSE(behind.evaluation_pending());
  behind.on_training_step(4000);
  EXPECT_TRUE(behind.evaluation_pending());
}

// Several simulators: another stream's training steps pass the next multiple while an evaluation
// still has episodes to start. It stands for that milestone too: no more episodes than one
// evaluation has.
TEST(EvaluationSchedule, AMilestoneReachedWhileOneIsPendingAddsNoEpisodes) {
  EvaluationSchedule s(settings(1000, 2, false, false), kStartEvaluated);
  s.on_training_step(1000);
  EXPECT_TRUE(s.next_episode().evaluation);  // one of its two episodes started
  s.on_training_step(2000);                  // the other stream trains on past 2000
  EXPECT_TRUE(s.next_episode().evaluation);
  EXPECT_FALSE(s.next_episode().evaluation) << "the evaluation grew past its 2 episodes";
  s.on_training_step(2999);
  EXPECT_FALSE(s.evaluation_pending());
  s.on_training_step(3000);
  EXPECT_TRUE(s.evaluation_pending());
}

TEST(EvaluationSchedule, EvaluateNowAddsOneUnlessOneIsPending) {
  EvaluationSchedule s(settings(1000, 2, false, true), kStartEvaluated);
  s.evaluate_now();
  EXPECT_EQ(next_episodes(s, 5).back().evaluation, false) << "one evaluation: 4 episodes";
  s.on_training_step(1000);
  s.evaluate_now();  // pending already: still one evaluation
  EXPECT_EQ(next_episodes(s, 5).back().evaluation, false);
  s.on_training_step(1999);
  EXPECT_FALSE(s.evaluation_pending()) << "evaluate_now moves no milestone";
}

// A new period set live (dynamic_reconfigure's eval_every_env_steps): the next evaluation at its
// first multiple after now; the one in progress runs to its end.
TEST(EvaluationSchedule, ANewPeriodCountsFromNowAndLetsTheRunningEvaluationEnd) {
  EvaluationSchedule s(settings(1000, 1, false, false), kStartEvaluated);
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
  EvaluationSchedule s(settings(1000, 1, false, true), kStartEvaluated);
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
