// DMC cartpole swingup: pole starts hanging down, reward for upright, centred, calm, cheap.
#pragma once

#include "prospec/sim/task.h"

namespace prospec::sim {

class CartpoleTask : public Task {
 public:
  CartpoleTask() = default;
  std::string name() const override { return "cartpole_swingup"; }
  std::string model_file() const override { return "cartpole.xml"; }
  int physics_steps_per_env_step() const override { return 1; }
  std::vector<std::string> probe_bodies() const override { return {"cart", "pole_1"}; }
  void initialize_episode(mjModel* model, mjData* data, std::mt19937_64& rng) const override;
  double reward(const mjModel* model, const mjData* data) const override;
  std::vector<float> observation(const mjModel* model, const mjData* data) const override;
  void check_model(const mjModel* model) const override;

  // The reward from the quantities it depends on (exposed for tests).
  static double reward_from(double cart_position, double pole_cosine, double angular_velocity,
                            double control);
};

}  // namespace prospec::sim
