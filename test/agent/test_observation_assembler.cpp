// ObservationAssembler: seq, episodes and steps, each step's reward by arrival in either order,
// the time limit and the robot's own episode end, resets, refused samples, which actions go to
// the robot. Plain values and a fake wall clock (seconds).
#include "prospec/agent/observation_assembler.h"

#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace prospec::agent {
namespace {

AssemblerOptions state_options(int episode_steps) {
  AssemblerOptions o;
  o.state_dim = 2;
  o.episode_steps = episode_steps;
  o.reward_timeout = 0.5;
  o.max_sample_age = 0.5;
  return o;
}

AssemblerSample sample(float x, double stamp = 0) {
  AssemblerSample s;
  s.state = {x, -x};
  s.stamp = stamp;
  return s;
}

TEST(ObservationAssemblerTest, NumbersStepsAndEpisodesAndEndsByTheTimeLimit) {
  ObservationAssembler a(state_options(2));
  ASSERT_EQ(a.add_sample(sample(1), 0.0), "");
  auto o = a.take(0.0);  // an episode's first goes out at once: it has no reward
  ASSERT_TRUE(o);
  EXPECT_EQ(o->seq, 0u);
  EXPECT_EQ(o->episode, 0u);
  EXPECT_EQ(o->step, 0u);
  EXPECT_TRUE(o->first);
  EXPECT_FALSE(o->last);
  EXPECT_EQ(o->state, (std::vector<float>{1, -1}));
  EXPECT_FALSE(a.take(0.1)) << "nothing waits";

  ASSERT_EQ(a.add_reward(0.25), "");
  ASSERT_EQ(a.add_sample(sample(2), 0.1), "");
  o = a.take(0.1);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->seq, 1u);
  EXPECT_EQ(o->step, 1u);
  EXPECT_FALSE(o->first);
  EXPECT_FALSE(o->last);
  EXPECT_FLOAT_EQ(o->reward, 0.25f);

  // Second action: the time limit (2 actions) ends the episode, not terminal.
  ASSERT_EQ(a.add_sample(sample(3), 0.2), "");
  EXPECT_FALSE(a.take(0.2)) << "waits for its reward";
  ASSERT_EQ(a.add_reward(0.5), "");
  o = a.take(0.25);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->step, 2u);
  EXPECT_TRUE(o->last);
  EXPECT_FALSE(o->terminal);
  EXPECT_FLOAT_EQ(o->discount, 1.0f);
  EXPECT_FLOAT_EQ(o->reward, 0.5f);
  EXPECT_FALSE(a.reset_due()) << "no reset asked for";

  // A reward after the last belongs to no step; the next sample starts episode 1.
  ASSERT_EQ(a.add_reward(9.0), "");
  ASSERT_EQ(a.add_sample(sample(4), 0.3), "");
  o = a.take(0.3);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->seq, 3u);
  EXPECT_EQ(o->episode, 1u);
  EXPECT_EQ(o->step, 0u);
  EXPECT_TRUE(o->first);
  EXPECT_FLOAT_EQ(o->reward, 0.0f);
  ASSERT_EQ(a.add_reward(1.0), "");
  ASSERT_EQ(a.add_sample(sample(5), 0.4), "");
  o = a.take(0.4);
  ASSERT_TRUE(o);
  EXPECT_FLOAT_EQ(o->reward, 1.0f) << "the reward after the last one did not carry over";
}

TEST(ObservationAssemblerTest, SeveralRewardsSumAndAMissingOneGoesOutAsZeroAfterTheTimeout) {
  ObservationAssembler a(state_options(0));
  a.add_reward(5.0);  // before the first observation: dropped
  a.add_sample(sample(0), 0.0);
  ASSERT_TRUE(a.take(0.0));
  a.add_reward(1.0);
  a.add_reward(2.0);
  a.add_sample(sample(1), 1.0);
  auto o = a.take(1.0);
  ASSERT_TRUE(o);
  EXPECT_FLOAT_EQ(o->reward, 3.0f);
  EXPECT_FALSE(o->reward_missing);

  a.add_sample(sample(2), 2.0);
  EXPECT_FALSE(a.take(2.49));
  o = a.take(2.5);
  ASSERT_TRUE(o);
  EXPECT_TRUE(o->reward_missing);
  EXPECT_FLOAT_EQ(o->reward, 0.0f);
  EXPECT_EQ(o->step, 2u);
}

TEST(ObservationAssemblerTest, WithoutARewardTopicEverySampleGoesOutAtOnce) {
  auto options = state_options(0);
  options.reward_expected = false;
  ObservationAssembler a(options);
  for (int i = 0; i < 3; ++i) {
    a.add_sample(sample(static_cast<float>(i)), 0.0);
    const auto o = a.take(0.0);
    ASSERT_TRUE(o);
    EXPECT_EQ(o->step, static_cast<uint32_t>(i));
    EXPECT_FALSE(o->reward_missing);
  }
}

TEST(ObservationAssemblerTest, TheRobotsEpisodeEndMakesTheNextObservationLastAndTerminal) {
  ObservationAssembler a(state_options(0));
  a.end_episode(true);  // no episode under way yet: nothing to end
  a.add_sample(sample(0), 0.0);
  auto o = a.take(0.0);
  ASSERT_TRUE(o);
  EXPECT_FALSE(o->last);
  a.end_episode(true);
  a.add_reward(-1.0);
  a.add_sample(sample(1), 0.1);
  o = a.take(0.1);
  ASSERT_TRUE(o);
  EXPECT_TRUE(o->last);
  EXPECT_TRUE(o->terminal);
  EXPECT_FLOAT_EQ(o->discount, 0.0f);
  a.add_sample(sample(2), 0.2);
  o = a.take(0.2);
  ASSERT_TRUE(o);
  EXPECT_TRUE(o->first);
  EXPECT_EQ(o->episode, 1u);
  // A time-limit end (end_episode(false)) is last but not terminal.
  a.end_episode(false);
  a.add_reward(0.0);
  a.add_sample(sample(3), 0.3);
  o = a.take(0.3);
  ASSERT_TRUE(o);
  EXPECT_TRUE(o->last);
  EXPECT_FALSE(o->terminal);
}

TEST(ObservationAssemblerTest, BadSamplesAreRefusedWithAReasonAndChangeNothing) {
  auto options = state_options(0);
  options.image_bytes = 12;
  ObservationAssembler a(options);
  AssemblerSample good = sample(1, 10.0);
  good.image.assign(12, 7);
  ASSERT_EQ(a.add_sample(good, 0.0), "");
  ASSERT_TRUE(a.take(0.0));

  std::vector<AssemblerSample> bad(5, good);
  bad[0].state = {1};                 // wrong size
  bad[1].state = {1, std::nanf("")};  // non-finite
  bad[2].image.assign(11, 0);         // wrong image size
  bad[3].age = 0.6;                   // stale
  bad[4].stamp = 9.0;                 // stamp goes back
  for (const auto& s : bad) {
    const std::string why = a.add_sample(s, 0.1);
    EXPECT_FALSE(why.empty());
    EXPECT_EQ(why.find('\n'), std::string::npos) << why;
  }
  a.add_reward(1.0);
  EXPECT_FALSE(a.take(5.0)) << "no refused sample was kept";
  EXPECT_EQ(a.next_seq(), 1u);
  EXPECT_FALSE(a.add_reward(std::nan("")).empty());
  ASSERT_EQ(a.add_sample(good, 5.0), "");
  const auto o = a.take(5.0);
  ASSERT_TRUE(o);
  EXPECT_FLOAT_EQ(o->reward, 1.0f) << "the refused reward added nothing";
}

TEST(ObservationAssemblerTest, ANewerSampleTakesThePlaceOfOneStillWaitingForItsReward) {
  ObservationAssembler a(state_options(0));
  a.add_sample(sample(0), 0.0);
  ASSERT_TRUE(a.take(0.0));
  a.add_sample(sample(1), 0.1);
  a.add_sample(sample(2), 0.2);
  EXPECT_EQ(a.replaced(), 1u);
  a.add_reward(1.0);
  const auto o = a.take(0.2);
  ASSERT_TRUE(o);
  EXPECT_EQ(o->state, (std::vector<float>{2, -2}));
  EXPECT_EQ(o->step, 1u);
}

TEST(ObservationAssemblerTest, AResetBetweenEpisodesDropsWhatCameBeforeItSettled) {
  auto options = state_options(1);
  options.reset_between_episodes = true;
  options.reset_settle = 0.1;
  ObservationAssembler a(options);
  a.add_sample(sample(0), 0.0);
  ASSERT_TRUE(a.take(0.0));
  a.add_reward(1.0);
  a.add_sample(sample(1), 0.1);
  ASSERT_TRUE(a.take(0.1)->last);
  EXPECT_TRUE(a.reset_due());
  EXPECT_FALSE(a.taking_samples(0.2));
  EXPECT_FALSE(a.add_sample(sample(2), 0.2).empty()) << "the robot is not reset yet";
  a.reset_started();
  EXPECT_FALSE(a.reset_due());
  EXPECT_FALSE(a.add_sample(sample(3), 0.3).empty()) << "resetting";
  a.reset_done(1.0);
  EXPECT_FALSE(a.taking_samples(1.05));
  EXPECT_FALSE(a.add_sample(sample(4), 1.05).empty()) << "before the reset settled";
  EXPECT_TRUE(a.taking_samples(1.2));
  EXPECT_FALSE(a.take(1.05));
  ASSERT_EQ(a.add_sample(sample(5), 1.2), "");
  const auto o = a.take(1.2);
  ASSERT_TRUE(o);
  EXPECT_TRUE(o->first);
  EXPECT_EQ(o->episode, 1u);
  EXPECT_EQ(o->state, (std::vector<float>{5, -5}));
}

TEST(ObservationAssemblerTest, OnlyActionsForTheEpisodeUnderWayAndNotOlderThanTheLastGoOut) {
  ObservationAssembler a(state_options(2));
  EXPECT_FALSE(a.accept_action(0)) << "no observation yet";
  a.add_sample(sample(0), 0.0);
  a.take(0.0);  // seq 0
  a.add_reward(0);
  a.add_sample(sample(1), 0.1);
  a.take(0.1);  // seq 1
  EXPECT_FALSE(a.accept_action(2)) << "answers an observation not yet sent";
  EXPECT_TRUE(a.accept_action(1));
  EXPECT_FALSE(a.accept_action(0)) << "older than the one sent";
  EXPECT_TRUE(a.accept_action(1)) << "the same answer again is harmless";
  a.add_reward(0);
  a.add_sample(sample(2), 0.2);
  ASSERT_TRUE(a.take(0.2)->last);  // seq 2
  EXPECT_FALSE(a.accept_action(2)) << "answers the last observation";
  a.add_sample(sample(3), 0.3);
  a.take(0.3);  // seq 3, episode 1
  EXPECT_FALSE(a.accept_action(1)) << "a past episode";
  EXPECT_TRUE(a.accept_action(3));
}

TEST(ObservationAssemblerTest, AFastSensorBecomesOneObservationPerSamplePeriod) {
  auto options = state_options(0);
  options.reward_expected = false;
  options.sample_period = 0.05;  // 20 Hz control
  ObservationAssembler a(options);
  int taken = 0;
  for (int i = 0; i < 490; ++i) {  // 0.98 s of 500 Hz joint states, stamped
    ASSERT_EQ(a.add_sample(sample(static_cast<float>(i), 10.0 + 0.002 * i), 0.0), "");
    if (a.take(0.0)) ++taken;
  }
  EXPECT_EQ(taken, 20) << "one per 50 ms (at 10.00, 10.05, .. 10.95 s), not drifting";
  EXPECT_EQ(a.skipped(), 470u);
  // A gap (the sensor paused): the schedule starts again at the next sample.
  ASSERT_EQ(a.add_sample(sample(0, 20.0), 0.0), "");
  EXPECT_TRUE(a.take(0.0));
  ASSERT_EQ(a.add_sample(sample(0, 20.03), 0.0), "");
  EXPECT_FALSE(a.take(0.0)) << "not due yet";
  ASSERT_EQ(a.add_sample(sample(0, 20.046), 0.0), "");
  EXPECT_TRUE(a.take(0.0)) << "within 10 % of due";
}

TEST(ObservationAssemblerTest, OptionsOutOfRangeAreRefused) {
  AssemblerOptions none;
  EXPECT_THROW(ObservationAssembler{none}, std::invalid_argument);
  auto negative = state_options(-1);
  EXPECT_THROW(ObservationAssembler{negative}, std::invalid_argument);
  auto timeout = state_options(0);
  timeout.reward_timeout = -1;
  EXPECT_THROW(ObservationAssembler{timeout}, std::invalid_argument);
}

}  // namespace
}  // namespace prospec::agent
