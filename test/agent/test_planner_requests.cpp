// PlannerRequests: k, t and the planner switch as services ask for them, within the ceilings.
#include <gtest/gtest.h>

#include "prospec/agent/planner_requests.h"

namespace prospec::agent {
namespace {

TEST(PlannerRequests, AcceptsWithinTheCeilingsAndRefusesOutsideChangingNothing) {
  PlannerRequests r(true, 3, 6, 32, 32);
  EXPECT_EQ(r.params().k, 3);
  EXPECT_EQ(r.params().t, 6);
  for (auto [k, t] : {std::pair{0, 2}, {2, -1}, {33, 2}, {2, 33}, {-1, -1}}) {
    auto refused = r.set(k, t);
    EXPECT_FALSE(refused.success) << k << "," << t;
    EXPECT_NE(refused.message.find("refused"), std::string::npos);
    EXPECT_EQ(refused.params.k, 3);
    EXPECT_EQ(r.params().t, 6);
  }
  auto ok = r.set(32, 1);
  EXPECT_TRUE(ok.success);
  EXPECT_EQ(ok.params.k, 32);
  EXPECT_EQ(r.params().t, 1);
  // t = 0, the critic alone, as the config takes it (prospec.planner_horizon's range).
  EXPECT_TRUE(r.set(3, 0).success);
  EXPECT_EQ(r.params().t, 0);
}

TEST(PlannerRequests, TheCeilingsAreNeverBelowTheRunsOwnValues) {
  PlannerRequests r(true, 64, 40, 32, 32);
  EXPECT_EQ(r.max_k(), 64);
  EXPECT_EQ(r.max_t(), 40);
  EXPECT_TRUE(r.set(3, 2).success);
  EXPECT_TRUE(r.set(64, 40).success);  // back to where it started
  EXPECT_FALSE(r.set(65, 2).success);
}

TEST(PlannerRequests, WithoutAPlannerNothingIsAccepted) {
  PlannerRequests r(false, 3, 6, 32, 32);
  EXPECT_FALSE(r.set(2, 2).success);
  EXPECT_FALSE(r.params().enabled);
  EXPECT_FALSE(r.planning());
  EXPECT_NE(r.set_planning(true), "");
  EXPECT_EQ(r.set_planning(false), "");  // off is always allowed
}

TEST(PlannerRequests, TheSwitchTurnsTrainingPlanningOffAndOn) {
  PlannerRequests r(true, 3, 6, 32, 32);
  EXPECT_TRUE(r.planning());
  EXPECT_EQ(r.set_planning(false), "");
  EXPECT_FALSE(r.planning());
  EXPECT_EQ(r.set_planning(true), "");
  EXPECT_TRUE(r.planning());
}

}  // namespace
}  // namespace prospec::agent
