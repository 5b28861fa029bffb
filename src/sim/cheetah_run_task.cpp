#include "prospec/sim/cheetah_run_task.h"

#include <limits>
#include <stdexcept>

#include "prospec/sim/dmc_physics.h"
#include "prospec/sim/tolerance.h"

namespace prospec::sim {

void CheetahRunTask::check_model(const mjModel* m) const {
  if (m->nq != 9 || m->nv != 9 || m->nu != 6 || m->njnt != 9)
    throw std::invalid_argument("cheetah model must have nq = nv = 9 (one per joint) and nu = 6");
  require_model_id(m, mjOBJ_SENSOR, "torso_subtreelinvel", "cheetah");
}

void CheetahRunTask::initialize_episode(mjModel* m, mjData* d, std::mt19937_64& rng) const {
  // Only the limited (leg) joints, not DMC's randomizer: the root stays at its reference.
  for (int j = 0; j < m->njnt; ++j)
    if (m->jnt_limited[j])
      d->qpos[m->jnt_qposadr[j]] =
          std::uniform_real_distribution<double>(m->jnt_range[2 * j], m->jnt_range[2 * j + 1])(rng);
  dmc_physics_step(m, d, kSettlingSteps);
  d->time = 0;
}

double CheetahRunTask::reward_from(double speed) {
  return tolerance(speed, {kRunSpeed, std::numeric_limits<double>::infinity(), kRunSpeed,
                           Sigmoid::kLinear, 0.0});
}

double CheetahRunTask::reward(const mjModel* m, const mjData* d) const {
  const int sensor = require_model_id(m, mjOBJ_SENSOR, "torso_subtreelinvel", "cheetah");
  return reward_from(d->sensordata[m->sensor_adr[sensor]]);  // subtreelinvel(torso).x
}

std::vector<float> CheetahRunTask::observation(const mjModel* m, const mjData* d) const {
  std::vector<float> obs;
  obs.reserve(m->nq - 1 + m->nv);
  for (int i = 1; i < m->nq; ++i) obs.push_back(static_cast<float>(d->qpos[i]));
  for (int i = 0; i < m->nv; ++i) obs.push_back(static_cast<float>(d->qvel[i]));
  return obs;
}

}  // namespace prospec::sim
