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

}  // namespace
}  // namespace prospec::sim
