// DMC walker: stand (speed 0), walk (speed 1), run (speed 8).
#pragma once

#include "prospec/sim/task.h"

namespace prospec::sim {

class WalkerTask : public Task {
 public:
  static constexpr double kStandHeight = 1.2;
  static constexpr double kWalkSpeed = 1.0;
  static constexpr double kRunSpeed = 8.0;

  // move_speed 0 = stand. Throws std::invalid_argument for a negative speed.
  WalkerTask(std::string name, double move_speed);

  std::string name() const override { return name_; }
  std::string model_file() const override { return "walker.xml"; }
  int physics_steps_per_env_step() const override { return 10; }  // 0.025 s / 0.0025 s
  std::vector<std::string> probe_bodies() const override;
  void initialize_episode(mjModel* model, mjData* data, std::mt19937_64& rng) const override;
  double reward(const mjModel* model, const mjData* data) const override;
  std::vector<float> observation(const mjModel* model, const mjData* data) const override;
  void check_model(const mjModel* model) const override;

  // The reward from the three quantities it depends on (exposed for tests).
  double reward_from(double torso_height, double torso_upright, double horizontal_velocity) const;

 private:
  std::string name_;
  double move_speed_;
};

}  // namespace prospec::sim
