#include "prospec/sim/reacher_task.h"

#include <cmath>
#include <stdexcept>

#include "prospec/sim/randomizers.h"
#include "prospec/sim/tolerance.h"

namespace prospec::sim {
namespace {

int geom(const mjModel* m, const char* name) {
  return require_model_id(m, mjOBJ_GEOM, name, "reacher");
}

}  // namespace

ReacherTask::ReacherTask(std::string name, double target_size)
    : name_(std::move(name)), target_size_(target_size) {
  if (!(target_size > 0)) throw std::invalid_argument("ReacherTask: target_size must be > 0");
}

void ReacherTask::check_model(const mjModel* m) const {
  if (m->nq != 2 || m->nv != 2 || m->nu != 2)
    throw std::invalid_argument("reacher model must have nq = nv = 2 and nu = 2");
  geom(m, "target");
  geom(m, "finger");
}

void ReacherTask::initialize_episode(mjModel* m, mjData* d, std::mt19937_64& rng) const {
  const int target = geom(m, "target");
  m->geom_size[3 * target] = target_size_;
  randomize_limited_and_rotational_joints(m, d, rng);
  const double angle = std::uniform_real_distribution<double>(0, 2 * M_PI)(rng);
  const double radius = std::uniform_real_distribution<double>(0.05, 0.20)(rng);
  m->geom_pos[3 * target] = radius * std::sin(angle);
  m->geom_pos[3 * target + 1] = radius * std::cos(angle);
}

double ReacherTask::reward_from(double distance, double radii) {
  return tolerance(distance, {0, radii, 0, Sigmoid::kGaussian, 0.1});
}

double ReacherTask::reward(const mjModel* m, const mjData* d) const {
  const int target = geom(m, "target"), finger = geom(m, "finger");
  const double dx = d->geom_xpos[3 * target] - d->geom_xpos[3 * finger];
  const double dy = d->geom_xpos[3 * target + 1] - d->geom_xpos[3 * finger + 1];
  // sqrt of the sum of squares, as numpy.linalg.norm computes it.
  return reward_from(std::sqrt(dx * dx + dy * dy),
                     m->geom_size[3 * target] + m->geom_size[3 * finger]);
}

std::vector<float> ReacherTask::observation(const mjModel* m, const mjData* d) const {
  const int target = geom(m, "target"), finger = geom(m, "finger");
  return {static_cast<float>(d->qpos[0]),
          static_cast<float>(d->qpos[1]),
          static_cast<float>(d->geom_xpos[3 * target] - d->geom_xpos[3 * finger]),
          static_cast<float>(d->geom_xpos[3 * target + 1] - d->geom_xpos[3 * finger + 1]),
          static_cast<float>(d->qvel[0]),
          static_cast<float>(d->qvel[1])};
}

}  // namespace prospec::sim
