// State observations on hand-made physics states: DMC's layout (the observation dict's
// entries in dm_control's order, flattened), values worked out by hand in the comments.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "prospec/sim/environment.h"

namespace prospec::sim {
namespace {

EnvironmentOptions state_only(const std::string& task) {
  EnvironmentOptions o;
  o.task = task;
  o.render = false;
  return o;
}

void expect_near(const std::vector<float>& obs, const std::vector<double>& expected, double tol) {
  ASSERT_EQ(obs.size(), expected.size());
  for (size_t i = 0; i < obs.size(); ++i) EXPECT_NEAR(obs[i], expected[i], tol) << "entry " << i;
}

// dm_control: position = [cart x, xmat zz, xmat xz] (bounded_position), then velocity = qvel.
// A hinge about +y by theta turns the pole's z axis (0 0 1) into (sin theta, 0, cos theta): its
// top leans towards +x, and the x component of that axis ('xz') is +sin theta.
TEST(CartpoleObservation, SineSignAndOrder) {
  Environment env(state_only("cartpole_swingup"));
  env.reset(0);
  // cart x 0.3, hinge 0.5 rad, cart velocity 0.7, hinge velocity -1.1.
  env.set_physics_state({0.3, 0.5, 0.7, -1.1});
  // cos 0.5 = 0.8775825619, sin 0.5 = 0.4794255386.
  expect_near(env.current_observation(), {0.3, 0.8775825619, 0.4794255386, 0.7, -1.1}, 1e-6);
  // Leaning the other way flips the sine only: sin(-0.5) = -0.4794255386.
  env.set_physics_state({-0.2, -0.5, 0, 0});
  expect_near(env.current_observation(), {-0.2, 0.8775825619, -0.4794255386, 0, 0}, 1e-6);
  // Hanging down, a quarter turn further: theta = pi + pi/2 = 3 pi / 2, cos 0, sin -1.
  env.set_physics_state({0, 1.5 * M_PI, 0, 0});
  expect_near(env.current_observation(), {0, 0, -1, 0, 0}, 1e-6);
}

// dm_control: position = [proximal, distal (jointpos), tip - spinner in x and z], velocity =
// [proximal, distal, hinge], touch = log1p([top, bottom]). The hinge axis is (0 -1 0): turning
// by theta maps the tip site (0 0 .13) to (-.13 sin theta, 0, .13 cos theta).
TEST(FingerObservation, LayoutAndTipGeometry) {
  Environment env(state_only("finger_spin"));
  env.reset(0);
  // Finger hanging down (proximal = its reference -pi/2, distal straight), far from the
  // spinner: no contact, touch = log1p(0) = 0. Spinner at a quarter turn.
  env.set_physics_state({-M_PI / 2, 0, M_PI / 2, 0.5, -0.7, 3.0});
  expect_near(env.current_observation(), {-M_PI / 2, 0, -0.13, 0, 0.5, -0.7, 3.0, 0, 0}, 1e-6);
  env.set_physics_state({-1.0, 0.4, 0, 0, 0, 0});
  expect_near(env.current_observation(), {-1.0, 0.4, 0, 0.13, 0, 0, 0, 0, 0}, 1e-6);
  // Proximal at 0, a quarter turn from its reference: the finger points along +x into the
  // spinner (tip reaches x = -.2 + .341 + .03 = .171, the capsule cap2 starts at .14).
  env.set_physics_state({0, 0, 0, 0, 0, 0});
  const auto touching = env.current_observation();
  EXPECT_GT(touching[7] + touching[8], 0) << "the fingertip presses on the spinner";
}

// dm_control: position = qpos (shoulder, wrist), to_target = target - fingertip (x, y),
// velocity = qvel. The fingertip sits .12 + .12 from the shoulder along the arm.
TEST(ReacherObservation, LayoutTargetAndReward) {
  Environment env(state_only("reacher_easy"));
  for (int episode = 0; episode < 20; ++episode) {
    env.reset();
    env.set_physics_state({0, 0, 0.3, -0.4});  // arm along +x: fingertip at (.24, 0)
    const auto along_x = env.current_observation();
    ASSERT_EQ(along_x.size(), 6u);
    EXPECT_NEAR(along_x[0], 0, 1e-9);
    EXPECT_NEAR(along_x[4], 0.3, 1e-6);
    EXPECT_NEAR(along_x[5], -0.4, 1e-6);
    const double tx = along_x[2] + 0.24, ty = along_x[3];
    // The target lies at a radius in [.05, .2] from the shoulder.
    const double r = std::sqrt(tx * tx + ty * ty);
    EXPECT_GE(r, 0.05 - 1e-6);
    EXPECT_LE(r, 0.20 + 1e-6);
    // Arm along +y: the fingertip moves by (-.24, +.24), to_target by (+.24, -.24).
    env.set_physics_state({M_PI / 2, 0, 0, 0});
    const auto along_y = env.current_observation();
    EXPECT_NEAR(along_y[2], along_x[2] + 0.24, 1e-6);
    EXPECT_NEAR(along_y[3], along_x[3] - 0.24, 1e-6);
    // Two-link inverse kinematics (both links .12) puts the fingertip on the target: reward 1.
    const double l = 0.12;
    const double wrist = std::acos((r * r - 2 * l * l) / (2 * l * l));
    const double shoulder =
        std::atan2(ty, tx) - std::atan2(l * std::sin(wrist), l + l * std::cos(wrist));
    env.set_physics_state({shoulder, wrist, 0, 0});
    const auto on_target = env.current_observation();
    EXPECT_NEAR(on_target[2], 0, 1e-5);
    EXPECT_NEAR(on_target[3], 0, 1e-5);
    EXPECT_EQ(env.current_reward(), 1.0);
    // The arm stretched away from the target: the fingertip is .24 + r >= .29 from it.
    env.set_physics_state({std::atan2(ty, tx) + M_PI, 0, 0, 0});
    EXPECT_EQ(env.current_reward(), 0.0);
  }
}

// dm_control: position = qpos[1:] (rootx dropped for translation invariance), velocity = qvel.
TEST(CheetahObservation, DropsRootX) {
  Environment env(state_only("cheetah_run"));
  env.reset(0);
  std::vector<double> state(18);
  for (int i = 0; i < 18; ++i) state[i] = 0.01 * (i + 1);  // qpos .01...09, qvel .10...18
  state[0] = 7.0;                                          // rootx: far along the track
  env.set_physics_state(state);
  std::vector<double> expected(state.begin() + 1, state.end());
  expect_near(env.current_observation(), expected, 1e-6);
}

// dm_control: position = qpos (cup x, cup z, ball x, ball z), velocity = qvel.
TEST(BallInCupObservation, QposThenQvel) {
  Environment env(state_only("ball_in_cup_catch"));
  env.reset(0);
  env.set_physics_state({0.1, -0.05, 0.02, 0.3, 1, 2, 3, 4});
  expect_near(env.current_observation(), {0.1, -0.05, 0.02, 0.3, 1, 2, 3, 4}, 1e-6);
}

}  // namespace
}  // namespace prospec::sim
