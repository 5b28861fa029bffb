// DMC cheetah run: a planar half-cheetah rewarded for forward speed, linearly from 0 m/s up to
// 10 m/s and 1 above.
#pragma once

#include "prospec/sim/task.h"

namespace prospec::sim {

class CheetahRunTask : public Task {
 public:
  static constexpr double kRunSpeed = 10.0;   // m/s
  static constexpr int kSettlingSteps = 200;  // physics steps after the random pose

  std::string name() const override { return "cheetah_run"; }
  std::string model_file() const override { return "cheetah.xml"; }
  int physics_steps_per_env_step() const override { return 1; }  // DMC's default: one timestep
  std::vector<std::string> probe_bodies() const override {
    return {"torso", "bthigh", "bshin", "bfoot", "fthigh", "fshin", "ffoot"};
  }
  // Each limited joint ~ U(its range) in joint order, then 200 physics steps (dm_control's
  // Physics.step(200), zero control) so the cheetah lands, then time = 0.
  void initialize_episode(mjModel* model, mjData* data, std::mt19937_64& rng) const override;
  double reward(const mjModel* model, const mjData* data) const override;
  // position (qpos without rootx: 8), velocity (qvel: 9).
  std::vector<float> observation(const mjModel* model, const mjData* data) const override;
  void check_model(const mjModel* model) const override;

  // tolerance(speed, bounds (10, inf), margin 10, linear, value_at_margin 0).
  static double reward_from(double speed);
};

}  // namespace prospec::sim
