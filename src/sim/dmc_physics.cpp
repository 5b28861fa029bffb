#include "prospec/sim/dmc_physics.h"

namespace prospec::sim {

void dmc_physics_step(const mjModel* m, mjData* d, int nstep) {
  if (nstep < 1) return;
  if (m->opt.integrator != mjINT_RK4) {
    mj_step2(m, d);
    for (int i = 1; i < nstep; ++i) mj_step(m, d);
  } else {
    for (int i = 0; i < nstep; ++i) mj_step(m, d);
  }
  mj_step1(m, d);
}

void dmc_forward_without_actuation(mjModel* m, mjData* d) {
  const int flags = m->opt.disableflags;
  m->opt.disableflags |= mjDSBL_ACTUATION;
  mj_forward(m, d);
  m->opt.disableflags = flags;
}

}  // namespace prospec::sim
