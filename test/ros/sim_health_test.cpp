// assess_sim_health: the simulator's /diagnostics level and what moves it to WARN.
#include "prospec/ros/sim_health.h"

#include <gtest/gtest.h>

namespace prospec::ros_bridge {
namespace {

SimInterval free_running(double sim_seconds) {
  SimInterval in;
  in.lock_step = false;
  in.real_time_factor = 2.0;
  in.wall_seconds = 1.0;
  in.sim_seconds = sim_seconds;
  in.steps = 25;
  return in;
}

TEST(SimHealthTest, FreeRunningBelowNinetyPercentOfTheAskedRateWarns) {
  EXPECT_FALSE(assess_sim_health(free_running(1.9)).warn);
  const SimHealth slow = assess_sim_health(free_running(1.7));
  EXPECT_TRUE(slow.warn);
  EXPECT_NE(slow.message.find("1.70x real time"), std::string::npos) << slow.message;
}

TEST(SimHealthTest, LockStepIsNotJudgedByItsRateButByInstabilitiesAndResends) {
  SimInterval in;
  in.wall_seconds = 1.0;
  in.sim_seconds = 0.1;  // a slow learner: lock-step waits, which is not a fault
  EXPECT_FALSE(assess_sim_health(in).warn);
  in.instabilities = 1;
  in.total_instabilities = 3;
  const SimHealth unstable = assess_sim_health(in);
  EXPECT_TRUE(unstable.warn);
  EXPECT_NE(unstable.message.find("instability"), std::string::npos);
  in.instabilities = 0;
  in.republished = 2;
  EXPECT_TRUE(assess_sim_health(in).warn);
}

}  // namespace
}  // namespace prospec::ros_bridge
