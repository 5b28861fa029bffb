// dm_control's Physics operations on the raw MuJoCo 2.2 API, so that our trajectories are
// dm_control's bit for bit. Where mjData is left after each call matters: the constraint
// solver warm-starts from qacc_warmstart, which mj_forward and mj_step rewrite, so an extra
// mj_forward after a step (looks harmless) moves the trajectory off dm_control's.
#pragma once

#include <mujoco/mujoco.h>

namespace prospec::sim {

// Physics.step(nstep): Euler: mj_step2 (finishing the step whose mj_step1 ran last time),
// nstep - 1 mj_step, then mj_step1, so positions, velocities and their sensors describe the
// new state. RK4: nstep mj_step (mj_step2 would integrate with Euler), then mj_step1.
// Acceleration-stage sensors (touch) keep the value of the last mj_step2 / mj_step, as there.
void dmc_physics_step(const mjModel* model, mjData* data, int nstep);

// Physics.forward() with actuation disabled: what Physics.reset() runs after mj_resetData and
// after_reset() runs after the task has set the initial state. The model's disable flags are
// restored before returning.
void dmc_forward_without_actuation(mjModel* model, mjData* data);

}  // namespace prospec::sim
