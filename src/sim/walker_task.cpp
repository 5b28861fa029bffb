#include "prospec/sim/walker_task.h"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "prospec/sim/randomizers.h"
#include "prospec/sim/tolerance.h"

namespace prospec::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr int kTorso = 1;  // body id of the torso (world is 0)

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
  if (require_model_id(m, mjOBJ_BODY, "torso", "walker") != kTorso)
    throw std::invalid_argument("walker model: torso must be body 1");
  require_model_id(m, mjOBJ_SENSOR, "torso_subtreelinvel", "walker");
}

// DMC's randomize_limited_and_rotational_joints: rooty ~ U(-pi, pi), each leg hinge ~ U(its
// range), in joint order; the root slides keep 0.
void WalkerTask::initialize_episode(mjModel* m, mjData* d, std::mt19937_64& rng) const {
  randomize_limited_and_rotational_joints(m, d, rng);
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
