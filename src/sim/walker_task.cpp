#include "prospec/sim/walker_task.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "prospec/sim/tolerance.h"

namespace prospec::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kTorso = 1;  // body id of the torso (world is 0)

int require_id(const mjModel* m, mjtObj type, const char* name) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::invalid_argument(std::string("walker model lacks '") + name + "'");
  return id;
}

}  // namespace

WalkerTask::WalkerTask(std::string name, double move_speed)
    : name_(std::move(name)), move_speed_(move_speed) {
  if (!(move_speed >= 0)) throw std::invalid_argument("WalkerTask: move_speed must be >= 0");
}

std::vector<std::string> WalkerTask::probe_bodies() const {
  return {"torso", "right_thigh", "right_leg", "right_foot", "left_thigh", "left_leg", "left_foot"};
}

void WalkerTask::check_model(const mjModel* m) const {
  if (m->nq != 9 || m->nv != 9 || m->nu != 6 || m->nbody != 8)
    throw std::invalid_argument("walker model must have nq = nv = 9, nu = 6 and 8 bodies");
  if (require_id(m, mjOBJ_BODY, "torso") != kTorso)
    throw std::invalid_argument("walker model: torso must be body 1");
  require_id(m, mjOBJ_SENSOR, "torso_subtreelinvel");
}

// DMC's randomize_limited_and_rotational_joints for a planar walker: every hinge, in joint
// order, uniform in its range (limited) or in [-pi, pi] (the free rooty); slides keep 0.
void WalkerTask::initialize_episode(mjModel* m, mjData* d, std::mt19937_64& rng) const {
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_HINGE) continue;
    const bool limited = m->jnt_limited[j];
    const double lo = limited ? m->jnt_range[2 * j] : -M_PI;
    const double hi = limited ? m->jnt_range[2 * j + 1] : M_PI;
    d->qpos[m->jnt_qposadr[j]] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  mju_zero(d->qvel, m->nv);
}

double WalkerTask::reward_from(double height, double upright, double velocity) const {
  const double standing =
      tolerance(height, {kStandHeight, kInf, kStandHeight / 2, Sigmoid::kGaussian, 0.1});
  const double upright_term = (1 + upright) / 2;
  const double stand_reward = (3 * standing + upright_term) / 4;
  if (move_speed_ == 0) return stand_reward;
  const double move =
      tolerance(velocity, {move_speed_, kInf, move_speed_ / 2, Sigmoid::kLinear, 0.5});
  return stand_reward * (5 * move + 1) / 6;
}

double WalkerTask::reward(const mjModel* m, const mjData* d) const {
  const double height = d->xpos[3 * kTorso + 2];
  const double upright = d->xmat[9 * kTorso + 8];
  const double velocity = d->sensordata[m->sensor_adr[0]];  // subtreelinvel(torso).x
  return reward_from(height, upright, velocity);
}

// 14 orientations (xx and xz of bodies 1..7), torso height, 9 joint velocities.
std::vector<float> WalkerTask::observation(const mjModel* m, const mjData* d) const {
  std::vector<float> obs;
  obs.reserve(2 * (m->nbody - 1) + 1 + m->nv);
  for (int b = 1; b < m->nbody; ++b) {
    obs.push_back(static_cast<float>(d->xmat[9 * b + 0]));
    obs.push_back(static_cast<float>(d->xmat[9 * b + 2]));
  }
  obs.push_back(static_cast<float>(d->xpos[3 * kTorso + 2]));
  for (int i = 0; i < m->nv; ++i) obs.push_back(static_cast<float>(d->qvel[i]));
  return obs;
}

}  // namespace prospec::sim
