// The lock-step action rules of the mujoco_sim node (no ROS needed).
#include <gtest/gtest.h>

#include <limits>

#include "prospec/ros/action_checks.h"
#include "prospec/ros/sim_lock_step.h"

namespace prospec::ros_bridge {
namespace {

TEST(LockStepGate, AcceptsOnlyTheAnswerToTheLatestObservationOnce) {
  LockStepGate gate;
  EXPECT_EQ(gate.check(0), ActionVerdict::kNoObservation);
  gate.observation_published(0, false);
  EXPECT_TRUE(gate.waiting_for_action());
  EXPECT_EQ(gate.check(1), ActionVerdict::kFuture);
  EXPECT_EQ(gate.check(0), ActionVerdict::kAccept);
  gate.consume();
  EXPECT_FALSE(gate.waiting_for_action());
  EXPECT_EQ(gate.check(0), ActionVerdict::kDuplicate);  // a doubled action: not stepped
  gate.observation_published(1, false);
  EXPECT_EQ(gate.check(0), ActionVerdict::kDuplicate);  // the answer to a republished 0
  EXPECT_EQ(gate.check(1), ActionVerdict::kAccept);
  gate.observation_published(2, true);
  EXPECT_EQ(gate.check(2), ActionVerdict::kAfterLast);
  gate.observation_published(3, false);  // the node resets at once after a last observation
  EXPECT_EQ(gate.check(2), ActionVerdict::kAfterLast);  // a late answer to it: not an error
  EXPECT_EQ(gate.check(1), ActionVerdict::kStale);
  EXPECT_EQ(gate.check(3), ActionVerdict::kAccept);
  gate.consume();
  gate.observation_published(4, false);
  EXPECT_EQ(gate.check(3), ActionVerdict::kDuplicate);
  EXPECT_EQ(gate.check(2), ActionVerdict::kAfterLast);
  EXPECT_EQ(gate.check(1), ActionVerdict::kStale);
  EXPECT_EQ(gate.check(std::numeric_limits<uint64_t>::max()), ActionVerdict::kFuture);
  EXPECT_EQ(gate.check(4), ActionVerdict::kAccept);
}

TEST(ActionProblem, LengthAndFiniteness) {
  core::TaskDescription spec;
  spec.task = "walker_walk";
  spec.action_dim = 2;
  spec.action_low = {-1, -1};
  spec.action_high = {1, 1};
  EXPECT_EQ(action_problem({0.5f, -0.5f}, spec), "");
  EXPECT_EQ(action_problem({5.f, -5.f}, spec), "");  // clipped later, not refused
  EXPECT_TRUE(action_out_of_bounds({5.f, 0.f}, spec));
  EXPECT_FALSE(action_out_of_bounds({1.f, -1.f}, spec));
  EXPECT_NE(action_problem({0.f}, spec).find("needs 2"), std::string::npos);
  EXPECT_NE(action_problem({0.f, std::numeric_limits<float>::quiet_NaN()}, spec).find("not finite"),
            std::string::npos);
  EXPECT_NE(action_problem({std::numeric_limits<float>::infinity(), 0.f}, spec), "");
}

}  // namespace
}  // namespace prospec::ros_bridge
