#include "prospec/sim/randomizers.h"

#include <cmath>
#include <stdexcept>

namespace prospec::sim {

void randomize_limited_and_rotational_joints(const mjModel* m, mjData* d, std::mt19937_64& rng) {
  for (int j = 0; j < m->njnt; ++j) {
    const int type = m->jnt_type[j];
    if (type == mjJNT_BALL || type == mjJNT_FREE)
      throw std::invalid_argument(
          "randomize_limited_and_rotational_joints: ball and free joints "
          "are not supported");
    double lo, hi;
    if (m->jnt_limited[j]) {
      lo = m->jnt_range[2 * j];
      hi = m->jnt_range[2 * j + 1];
    } else if (type == mjJNT_HINGE) {
      lo = -M_PI;
      hi = M_PI;
    } else {
      continue;  // an unlimited slide (a planar root) stays where it is
    }
    d->qpos[m->jnt_qposadr[j]] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
}

}  // namespace prospec::sim
