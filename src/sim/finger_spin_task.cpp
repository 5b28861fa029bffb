#include "prospec/sim/finger_spin_task.h"

#include <cmath>
#include <stdexcept>

#include "prospec/sim/dmc_physics.h"
#include "prospec/sim/randomizers.h"

namespace prospec::sim {
namespace {

const mjtNum* sensor(const mjModel* m, const mjData* d, const char* name) {
  return d->sensordata + m->sensor_adr[require_model_id(m, mjOBJ_SENSOR, name, "finger")];
}

}  // namespace

void FingerSpinTask::check_model(const mjModel* m) const {
  if (m->nq != 3 || m->nv != 3 || m->nu != 2)
    throw std::invalid_argument("finger model must have nq = nv = 3 and nu = 2");
  for (const char* s : {"proximal", "distal", "proximal_velocity", "distal_velocity",
                        "hinge_velocity", "tip", "spinner", "touchtop", "touchbottom"})
    require_model_id(m, mjOBJ_SENSOR, s, "finger");
  require_model_id(m, mjOBJ_SITE, "target", "finger");
  require_model_id(m, mjOBJ_SITE, "tip", "finger");
  require_model_id(m, mjOBJ_JOINT, "hinge", "finger");
}

void FingerSpinTask::initialize_episode(mjModel* m, mjData* d, std::mt19937_64& rng) const {
  // DMC's Spin changes these model fields at every episode start; they stay the same across
  // episodes, so doing it here again is harmless and keeps the order of events DMC's.
  m->site_rgba[4 * require_model_id(m, mjOBJ_SITE, "target", "finger") + 3] = 0;
  m->site_rgba[4 * require_model_id(m, mjOBJ_SITE, "tip", "finger") + 3] = 0;
  const int hinge = require_model_id(m, mjOBJ_JOINT, "hinge", "finger");
  m->dof_damping[m->jnt_dofadr[hinge]] = kSpinHingeDamping;
  for (int attempt = 0; attempt < kMaxResetAttempts; ++attempt) {
    randomize_limited_and_rotational_joints(m, d, rng);
    dmc_forward_without_actuation(m, d);  // after_reset: contacts of the drawn state
    if (d->ncon == 0) return;
  }
  throw std::runtime_error("finger_spin: no collision-free initial state after " +
                           std::to_string(kMaxResetAttempts) + " attempts");
}

double FingerSpinTask::reward_from(double hinge_velocity) {
  return hinge_velocity <= -kSpinVelocity ? 1.0 : 0.0;
}

double FingerSpinTask::reward(const mjModel* m, const mjData* d) const {
  return reward_from(sensor(m, d, "hinge_velocity")[0]);
}

std::vector<float> FingerSpinTask::observation(const mjModel* m, const mjData* d) const {
  const mjtNum* tip = sensor(m, d, "tip");
  const mjtNum* spinner = sensor(m, d, "spinner");
  const double values[] = {sensor(m, d, "proximal")[0],
                           sensor(m, d, "distal")[0],
                           tip[0] - spinner[0],
                           tip[2] - spinner[2],
                           sensor(m, d, "proximal_velocity")[0],
                           sensor(m, d, "distal_velocity")[0],
                           sensor(m, d, "hinge_velocity")[0],
                           std::log1p(sensor(m, d, "touchtop")[0]),
                           std::log1p(sensor(m, d, "touchbottom")[0])};
  return std::vector<float>(std::begin(values), std::end(values));
}

}  // namespace prospec::sim
