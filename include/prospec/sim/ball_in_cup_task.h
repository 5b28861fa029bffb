// DMC ball_in_cup catch: a cup on x-z slides, a ball on a 0.3 m string; reward 1 while the ball
// is inside the cup's target box, else 0.
#pragma once

#include "prospec/sim/task.h"

namespace prospec::sim {

class BallInCupTask : public Task {
 public:
  static constexpr int kMaxResetAttempts = 10000;  // DMC loops until collision-free

  std::string name() const override { return "ball_in_cup_catch"; }
  std::string model_file() const override { return "ball_in_cup.xml"; }
  int physics_steps_per_env_step() const override { return 10; }  // 0.02 s / 0.002 s
  std::vector<std::string> probe_bodies() const override { return {"ball", "cup"}; }
  // ball_x ~ U(-.2, .2), ball_z ~ U(.2, .5), drawn again while the ball touches anything
  // (std::runtime_error after kMaxResetAttempts; DMC would loop on).
  void initialize_episode(mjModel* model, mjData* data, std::mt19937_64& rng) const override;
  double reward(const mjModel* model, const mjData* data) const override;
  // position (qpos: cup x, cup z, ball x, ball z), velocity (qvel, same order).
  std::vector<float> observation(const mjModel* model, const mjData* data) const override;
  void check_model(const mjModel* model) const override;

  // 1 when |target - ball| < target half size - ball radius, strictly, in x and in z.
  static double reward_from(double ball_to_target_x, double ball_to_target_z, double target_half_x,
                            double target_half_z, double ball_radius);
};

}  // namespace prospec::sim
