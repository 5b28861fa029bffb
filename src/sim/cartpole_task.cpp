#include "prospec/sim/cartpole_task.h"

#include <cmath>
#include <stdexcept>

#include "prospec/sim/tolerance.h"

namespace prospec::sim {
namespace {
constexpr int kPole = 2;  // body id of pole_1 (world 0, cart 1)
}

void CartpoleTask::check_model(const mjModel* m) const {
  if (m->nq != 2 || m->nv != 2 || m->nu != 1 || m->nbody != 3)
    throw std::invalid_argument("cartpole model must have nq = nv = 2, nu = 1 and 3 bodies");
  if (mj_name2id(m, mjOBJ_BODY, "pole_1") != kPole)
    throw std::invalid_argument("cartpole model: pole_1 must be body 2");
}

// Swingup: the pole hangs down (hinge = pi) with a little noise everywhere.
void CartpoleTask::initialize_episode(mjModel* m, mjData* d, std::mt19937_64& rng) const {
  std::normal_distribution<double> normal(0.0, 1.0);
  d->qpos[0] = 0.01 * normal(rng);
  d->qpos[1] = M_PI + 0.01 * normal(rng);
  for (int i = 0; i < m->nv; ++i) d->qvel[i] = 0.01 * normal(rng);
}

double CartpoleTask::reward_from(double x, double cosine, double angular_velocity, double control) {
  const double upright = (cosine + 1) / 2;
  const double centered = (1 + tolerance(x, {0, 0, 2, Sigmoid::kGaussian, 0.1})) / 2;
  const double small_control = (4 + tolerance(control, {0, 0, 1, Sigmoid::kQuadratic, 0.0})) / 5;
  const double small_velocity =
      (1 + tolerance(angular_velocity, {0, 0, 5, Sigmoid::kGaussian, 0.1})) / 2;
  return upright * small_control * small_velocity * centered;
}

double CartpoleTask::reward(const mjModel*, const mjData* d) const {
  return reward_from(d->qpos[0], d->xmat[9 * kPole + 8], d->qvel[1], d->ctrl[0]);
}

// DMC's bounded_position then velocity: cart x, the pole's xmat 'zz' (element 8, cos) and 'xz'
// (element 2, +sin of the hinge angle; 'zx', element 6, would be -sin), then qvel.
std::vector<float> CartpoleTask::observation(const mjModel*, const mjData* d) const {
  return {static_cast<float>(d->qpos[0]), static_cast<float>(d->xmat[9 * kPole + 8]),
          static_cast<float>(d->xmat[9 * kPole + 2]), static_cast<float>(d->qvel[0]),
          static_cast<float>(d->qvel[1])};
}

}  // namespace prospec::sim
