// dm_control's randomize_limited_and_rotational_joints (suite/utils/randomizers.py) for the
// joint types our models use.
#pragma once

#include <mujoco/mujoco.h>

#include <random>

namespace prospec::sim {

// In joint order: a limited hinge or slide ~ U(its range), an unlimited hinge ~ U(-pi, pi);
// unlimited slides keep their value. Throws std::invalid_argument on a ball or free joint
// (no model here has one; DMC would draw a quaternion).
void randomize_limited_and_rotational_joints(const mjModel* model, mjData* data,
                                             std::mt19937_64& rng);

}  // namespace prospec::sim
