// DMC reacher (easy, hard): a two-link planar arm must touch a target placed at random each
// episode; reward 1 while the fingertip and the target overlap, else 0.
#pragma once

#include "prospec/sim/task.h"

namespace prospec::sim {

class ReacherTask : public Task {
 public:
  static constexpr double kEasyTarget = 0.05;  // target radius of reacher_easy (hard: 0.015)

  // Throws std::invalid_argument for a target size <= 0.
  ReacherTask(std::string name, double target_size);

  std::string name() const override { return name_; }
  std::string model_file() const override { return "reacher.xml"; }
  int physics_steps_per_env_step() const override { return 1; }  // DMC's default: one timestep
  std::vector<std::string> probe_bodies() const override { return {"finger", "hand", "arm"}; }
  // Target radius, joint angles (shoulder ~ U(-pi, pi), wrist ~ U(its range)), then the
  // target at angle ~ U(0, 2 pi), radius ~ U(.05, .2): x = r sin, y = r cos.
  void initialize_episode(mjModel* model, mjData* data, std::mt19937_64& rng) const override;
  double reward(const mjModel* model, const mjData* data) const override;
  // position (qpos, 2), to_target (target minus fingertip, x and y), velocity (qvel, 2).
  std::vector<float> observation(const mjModel* model, const mjData* data) const override;
  void check_model(const mjModel* model) const override;

  // tolerance(distance, bounds (0, target radius + fingertip radius)), no margin.
  static double reward_from(double finger_to_target_distance, double radii);

 private:
  std::string name_;
  double target_size_;
};

}  // namespace prospec::sim
