// DMC finger spin: a two-link finger must keep a free body on a hinge spinning; reward 1 while
// the hinge turns faster than 15 rad/s in the negative sense, else 0.
#pragma once

#include "prospec/sim/task.h"

namespace prospec::sim {

class FingerSpinTask : public Task {
 public:
  static constexpr double kSpinVelocity = 15.0;  // rad/s
  static constexpr double kSpinHingeDamping = 0.03;
  static constexpr int kMaxResetAttempts = 1000;  // collision-free initial states, as DMC

  std::string name() const override { return "finger_spin"; }
  std::string model_file() const override { return "finger.xml"; }
  int physics_steps_per_env_step() const override { return 2; }  // 0.02 s / 0.01 s
  std::vector<std::string> probe_bodies() const override {
    return {"distal", "proximal", "spinner"};
  }
  // Spin's episode start: hides the target and tip sites, sets the hinge damping to 0.03, then
  // draws joint angles until the finger does not touch the spinner (std::runtime_error after
  // kMaxResetAttempts).
  void initialize_episode(mjModel* model, mjData* data, std::mt19937_64& rng) const override;
  double reward(const mjModel* model, const mjData* data) const override;
  // position (proximal, distal angles; tip x, z relative to the spinner), velocity (proximal,
  // distal, hinge), touch (log1p of the top and bottom touch sensors): 9 values.
  std::vector<float> observation(const mjModel* model, const mjData* data) const override;
  void check_model(const mjModel* model) const override;

  static double reward_from(double hinge_velocity);
};

}  // namespace prospec::sim
