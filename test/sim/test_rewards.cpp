// Task rewards at hand-picked states; expected values worked out by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>

#include "prospec/sim/cartpole_task.h"
#include "prospec/sim/environment.h"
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

}  // namespace
}  // namespace prospec::sim
