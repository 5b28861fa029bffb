// Task rewards at hand-picked states; expected values worked out by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>

#include "prospec/sim/ball_in_cup_task.h"
#include "prospec/sim/cartpole_task.h"
#include "prospec/sim/cheetah_run_task.h"
#include "prospec/sim/environment.h"
#include "prospec/sim/finger_spin_task.h"
#include "prospec/sim/reacher_task.h"
#include "prospec/sim/walker_task.h"

namespace prospec::sim {
namespace {

TEST(WalkerReward, Stand) {
  WalkerTask stand("walker_stand", 0);
  // Tall and upright: standing = 1, upright = (1 + 1) / 2 = 1 -> (3 + 1) / 4 = 1.
  EXPECT_NEAR(stand.reward_from(1.3, 1.0, 0.0), 1.0, 1e-12);
  // Height 0.6 is one margin (0.6) below 1.2: standing = 0.1; upright 0 -> 0.5.
  // (3 * 0.1 + 0.5) / 4 = 0.2.
  EXPECT_NEAR(stand.reward_from(0.6, 0.0, 0.0), 0.2, 1e-12);
  // Upside down at full height: (3 * 1 + 0) / 4 = 0.75. Speed does not matter for stand.
  EXPECT_NEAR(stand.reward_from(1.25, -1.0, 5.0), 0.75, 1e-12);
}

TEST(WalkerReward, Walk) {
  WalkerTask walk("walker_walk", 1);
  // stand_reward 1, vx = 1 reaches the speed: move = 1 -> (5 + 1) / 6 = 1.
  EXPECT_NEAR(walk.reward_from(1.3, 1.0, 1.0), 1.0, 1e-12);
  // vx = 0.5: d = 0.5 / 0.5 = 1, s = 0.5 -> move 0.5 -> (2.5 + 1) / 6 = 0.583333.
  EXPECT_NEAR(walk.reward_from(1.3, 1.0, 0.5), 3.5 / 6, 1e-12);
  // vx = 0: d = 2, s = 1 -> move 0 -> 1 / 6.
  EXPECT_NEAR(walk.reward_from(1.3, 1.0, 0.0), 1.0 / 6, 1e-12);
  // Fallen (stand_reward 0.2, see Stand) and half speed: 0.2 * 3.5 / 6 = 0.116667.
  EXPECT_NEAR(walk.reward_from(0.6, 0.0, 0.5), 0.2 * 3.5 / 6, 1e-12);
}

TEST(WalkerReward, Run) {
  WalkerTask run("walker_run", 8);
  // margin 4: vx = 4 -> d = 1, s = 0.5 -> move 0.5 -> 3.5 / 6.
  EXPECT_NEAR(run.reward_from(1.3, 1.0, 4.0), 3.5 / 6, 1e-12);
  // vx = 6: d = 0.5, s = 0.25, move 0.75 -> (3.75 + 1) / 6 = 0.791667.
  EXPECT_NEAR(run.reward_from(1.3, 1.0, 6.0), 4.75 / 6, 1e-12);
  EXPECT_NEAR(run.reward_from(1.3, 1.0, 10.0), 1.0, 1e-12);
  // Walking speed is nearly nothing for run: vx = 1, d = 1.75, s = 0.875, move 0.125.
  EXPECT_NEAR(run.reward_from(1.3, 1.0, 1.0), (5 * 0.125 + 1) / 6, 1e-12);
}

TEST(CartpoleReward, Swingup) {
  // Balanced, centred, still, no force: every factor 1.
  EXPECT_NEAR(CartpoleTask::reward_from(0, 1, 0, 0), 1.0, 1e-12);
  // Hanging down: upright = (cos + 1) / 2 = 0.
  EXPECT_NEAR(CartpoleTask::reward_from(0, -1, 0, 0), 0.0, 1e-12);
  // x = 2 (one margin): centered = (1 + 0.1) / 2 = 0.55; ctrl = 1: quadratic d = 1 -> 0,
  // small_control = 4 / 5 = 0.8; angular velocity 5: (1 + 0.1) / 2 = 0.55.
  // 1 * 0.8 * 0.55 * 0.55 = 0.242.
  EXPECT_NEAR(CartpoleTask::reward_from(2, 1, 5, 1), 0.242, 1e-12);
  // Horizontal pole (cos 0): upright 0.5; ctrl 0.5: 1 - 0.25 = 0.75, (4 + 0.75) / 5 = 0.95.
  EXPECT_NEAR(CartpoleTask::reward_from(0, 0, 0, 0.5), 0.475, 1e-12);
}

TEST(FingerSpinReward, SparseOnHingeVelocity) {
  // 1 when the hinge turns at -15 rad/s or faster (the negative sense), the bound included.
  EXPECT_EQ(FingerSpinTask::reward_from(-15.0), 1.0);
  EXPECT_EQ(FingerSpinTask::reward_from(-40.0), 1.0);
  EXPECT_EQ(FingerSpinTask::reward_from(-14.99), 0.0);
  EXPECT_EQ(FingerSpinTask::reward_from(20.0), 0.0);  // fast, but the wrong way round
}

TEST(ReacherReward, TouchingTheTarget) {
  // Easy: radii = target .05 + fingertip .01 = .06; no margin: an indicator of [0, .06].
  EXPECT_EQ(ReacherTask::reward_from(0.0, 0.06), 1.0);
  EXPECT_EQ(ReacherTask::reward_from(0.06, 0.06), 1.0);  // the bound is inside
  EXPECT_EQ(ReacherTask::reward_from(0.0601, 0.06), 0.0);
  EXPECT_EQ(ReacherTask::reward_from(0.2, 0.06), 0.0);
}

TEST(CheetahReward, LinearUpToRunSpeed) {
  // bounds (10, inf), margin 10, linear, value_at_margin 0: below 10, d = (10 - v) / 10 and
  // s = d * (1 - 0) = d, reward 1 - s while s < 1: so v / 10 for 0 < v < 10.
  EXPECT_NEAR(CheetahRunTask::reward_from(10.0), 1.0, 1e-12);
  EXPECT_NEAR(CheetahRunTask::reward_from(14.0), 1.0, 1e-12);
  EXPECT_NEAR(CheetahRunTask::reward_from(5.0), 0.5, 1e-12);
  EXPECT_NEAR(CheetahRunTask::reward_from(2.5), 0.25, 1e-12);
  EXPECT_NEAR(CheetahRunTask::reward_from(0.0), 0.0, 1e-12);  // d = 1: s = 1 is not < 1
  EXPECT_NEAR(CheetahRunTask::reward_from(-3.0), 0.0, 1e-12);
}

TEST(BallInCupReward, BallInsideTheTargetBox) {
  // Target box half sizes .05 (x, z), ball radius .025: |dx|, |dz| < .025, strictly.
  EXPECT_EQ(BallInCupTask::reward_from(0.0, 0.0, 0.05, 0.05, 0.025), 1.0);
  EXPECT_EQ(BallInCupTask::reward_from(0.02, -0.02, 0.05, 0.05, 0.025), 1.0);
  EXPECT_EQ(BallInCupTask::reward_from(0.025, 0.0, 0.05, 0.05, 0.025), 0.0);
  EXPECT_EQ(BallInCupTask::reward_from(0.0, -0.03, 0.05, 0.05, 0.025), 0.0);
}

// The same rewards read from the physics: checks the sensor / xpos / xmat wiring.
TEST(TaskReward, FromPhysicsState) {
  EnvironmentOptions o;
  o.render = false;
  o.task = "walker_walk";
  Environment walker(o);
  walker.reset(0);
  std::vector<double> state(18, 0.0);  // qpos = 0: torso upright at z = 1.3
  walker.set_physics_state(state);
  EXPECT_NEAR(walker.current_reward(), 1.0 / 6, 1e-9);  // standing still
  state[9 + 1] = 1.0;  // rootx velocity 1: the whole walker moves at vx = 1
  walker.set_physics_state(state);
  EXPECT_NEAR(walker.current_reward(), 1.0, 1e-9);

  o.task = "cartpole_swingup";
  Environment cartpole(o);
  cartpole.reset(0);
  cartpole.set_physics_state({0, 0, 0, 0});  // pole straight up, ctrl 0 after reset
  EXPECT_NEAR(cartpole.current_reward(), 1.0, 1e-9);
  cartpole.set_physics_state({0, M_PI, 0, 0});
  EXPECT_NEAR(cartpole.current_reward(), 0.0, 1e-9);
  const auto obs = cartpole.current_observation();
  ASSERT_EQ(obs.size(), 5u);
  EXPECT_NEAR(obs[1], -1.0, 1e-6);  // cosine
  EXPECT_NEAR(obs[2], 0.0, 1e-6);   // sine
}

TEST(TaskReward, FromPhysicsStateNewTasks) {
  EnvironmentOptions o;
  o.render = false;
  o.task = "finger_spin";
  Environment finger(o);
  finger.reset(0);
  // Finger hanging straight down (proximal at its reference -pi/2), spinner turning at -20.
  finger.set_physics_state({-M_PI / 2, 0, 0, 0, 0, -20});
  EXPECT_EQ(finger.current_reward(), 1.0);
  finger.set_physics_state({-M_PI / 2, 0, 0, 0, 0, -10});
  EXPECT_EQ(finger.current_reward(), 0.0);

  o.task = "cheetah_run";
  Environment cheetah(o);
  cheetah.reset(0);
  // Every body moving at rootx velocity 5: subtree linear velocity x = 5, reward 5 / 10.
  std::vector<double> state(18, 0.0);
  state[9] = 5.0;
  cheetah.set_physics_state(state);
  EXPECT_NEAR(cheetah.current_reward(), 0.5, 1e-9);

  o.task = "ball_in_cup_catch";
  Environment cup(o);
  cup.reset(0);
  // The cup at rest: its target box centre at (0, .6 - .05) = (0, .55). The ball body starts at
  // z = .2, so ball_z = .35 puts it at the centre; .03 higher is outside (.03 > .025).
  cup.set_physics_state({0, 0, 0, 0.35, 0, 0, 0, 0});
  EXPECT_EQ(cup.current_reward(), 1.0);
  cup.set_physics_state({0, 0, 0.02, 0.35, 0, 0, 0, 0});
  EXPECT_EQ(cup.current_reward(), 1.0);
  cup.set_physics_state({0, 0, 0, 0.38, 0, 0, 0, 0});
  EXPECT_EQ(cup.current_reward(), 0.0);
  // Moving the cup moves the target: cup_x = .1 with the ball at x = .1 is inside again.
  cup.set_physics_state({0.1, 0, 0.1, 0.35, 0, 0, 0, 0});
  EXPECT_EQ(cup.current_reward(), 1.0);
}

}  // namespace
}  // namespace prospec::sim
