#include "prospec/sim/ball_in_cup_task.h"

#include <cmath>
#include <stdexcept>

#include "prospec/sim/dmc_physics.h"

namespace prospec::sim {

void BallInCupTask::check_model(const mjModel* m) const {
  if (m->nq != 4 || m->nv != 4 || m->nu != 2)
    throw std::invalid_argument("ball_in_cup model must have nq = nv = 4 and nu = 2");
  require_model_id(m, mjOBJ_SITE, "target", "ball_in_cup");
  require_model_id(m, mjOBJ_BODY, "ball", "ball_in_cup");
  require_model_id(m, mjOBJ_GEOM, "ball", "ball_in_cup");
  require_model_id(m, mjOBJ_JOINT, "ball_x", "ball_in_cup");
  require_model_id(m, mjOBJ_JOINT, "ball_z", "ball_in_cup");
}

void BallInCupTask::initialize_episode(mjModel* m, mjData* d, std::mt19937_64& rng) const {
  const int x = m->jnt_qposadr[require_model_id(m, mjOBJ_JOINT, "ball_x", "ball_in_cup")];
  const int z = m->jnt_qposadr[require_model_id(m, mjOBJ_JOINT, "ball_z", "ball_in_cup")];
  for (int attempt = 0; attempt < kMaxResetAttempts; ++attempt) {
    d->qpos[x] = std::uniform_real_distribution<double>(-0.2, 0.2)(rng);
    d->qpos[z] = std::uniform_real_distribution<double>(0.2, 0.5)(rng);
    dmc_forward_without_actuation(m, d);  // after_reset: contacts of the drawn state
    if (d->ncon == 0) return;
  }
  throw std::runtime_error("ball_in_cup_catch: no collision-free initial state");
}

double BallInCupTask::reward_from(double dx, double dz, double half_x, double half_z,
                                  double ball_radius) {
  return std::abs(dx) < half_x - ball_radius && std::abs(dz) < half_z - ball_radius ? 1.0 : 0.0;
}

double BallInCupTask::reward(const mjModel* m, const mjData* d) const {
  const int target = require_model_id(m, mjOBJ_SITE, "target", "ball_in_cup");
  const int ball = require_model_id(m, mjOBJ_BODY, "ball", "ball_in_cup");
  const int ball_geom = require_model_id(m, mjOBJ_GEOM, "ball", "ball_in_cup");
  return reward_from(d->site_xpos[3 * target] - d->xpos[3 * ball],
                     d->site_xpos[3 * target + 2] - d->xpos[3 * ball + 2], m->site_size[3 * target],
                     m->site_size[3 * target + 2], m->geom_size[3 * ball_geom]);
}

std::vector<float> BallInCupTask::observation(const mjModel* m, const mjData* d) const {
  std::vector<float> obs;
  obs.reserve(m->nq + m->nv);
  for (int i = 0; i < m->nq; ++i) obs.push_back(static_cast<float>(d->qpos[i]));
  for (int i = 0; i < m->nv; ++i) obs.push_back(static_cast<float>(d->qvel[i]));
  return obs;
}

}  // namespace prospec::sim
