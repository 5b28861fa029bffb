// assess_agent_health: each level of the agent's /diagnostics status and what moves it there.
#include "prospec/agent/agent_health.h"

#include <gtest/gtest.h>

namespace prospec::agent {
namespace {

AgentHealthInputs learning_inputs() {
  AgentHealthInputs in;
  in.stats.env_steps = 5000;
  in.stats.updates = 400;
  in.stats.updates_per_second = 12.5f;
  in.since_observation = 0.1;
  in.random_env_steps = 1000;
  return in;
}

TEST(AgentHealthTest, LearningWithObservationsAndUpdatesIsOk) {
  const Health h = assess_agent_health(learning_inputs(), {});
  EXPECT_EQ(h.level, HealthLevel::kOk);
  EXPECT_NE(h.message.find("12.5 updates/s"), std::string::npos) << h.message;
  EXPECT_FALSE(h.values.empty());
}

TEST(AgentHealthTest, NoUpdatesIsAWarningOnlyOnceLearningIsDue) {
  auto in = learning_inputs();
  in.stats.updates_per_second = 0;
  EXPECT_EQ(assess_agent_health(in, {}).level, HealthLevel::kWarn);
  in.stats.env_steps = 500;  // random phase: no updates expected
  EXPECT_EQ(assess_agent_health(in, {}).level, HealthLevel::kOk);
  in.stats.env_steps = 5000;
  in.done = true;  // training finished: no updates expected
  EXPECT_EQ(assess_agent_health(in, {}).level, HealthLevel::kOk);
  in.done = false;
  in.paused = true;  // the user paused learning
  const Health paused = assess_agent_health(in, {});
  EXPECT_EQ(paused.level, HealthLevel::kOk);
  EXPECT_NE(paused.message.find("paused"), std::string::npos) << paused.message;
  in.paused = false;
  in.evaluating = true;  // the learner is paused for an evaluation episode
  const Health evaluating = assess_agent_health(in, {});
  EXPECT_EQ(evaluating.level, HealthLevel::kOk);
  EXPECT_NE(evaluating.message.find("evaluating"), std::string::npos) << evaluating.message;
}

TEST(AgentHealthTest, SilenceWarnsThenErrs) {
  auto in = learning_inputs();
  HealthThresholds limits;
  limits.warn_silence = 5;
  limits.error_silence = 30;
  in.since_observation = 4.9;
  EXPECT_EQ(assess_agent_health(in, limits).level, HealthLevel::kOk);
  in.since_observation = 5.0;
  EXPECT_EQ(assess_agent_health(in, limits).level, HealthLevel::kWarn);
  in.since_observation = 30.0;
  const Health h = assess_agent_health(in, limits);
  EXPECT_EQ(h.level, HealthLevel::kError);
  EXPECT_NE(h.message.find("no observation for 30 s"), std::string::npos) << h.message;
  in.since_observation.reset();
  EXPECT_EQ(assess_agent_health(in, limits).level, HealthLevel::kWarn);
}

TEST(AgentHealthTest, AFailedLearnerIsAnErrorWhateverElseHolds) {
  auto in = learning_inputs();
  in.learner_error = "critic loss is not finite";
  const Health h = assess_agent_health(in, {});
  EXPECT_EQ(h.level, HealthLevel::kError);
  EXPECT_NE(h.message.find("critic loss is not finite"), std::string::npos);
}

}  // namespace
}  // namespace prospec::agent
