# Issue 28, finger_spin against BRO's 979 (SimbaV2 727, MR.Q 733): BRO takes several updates
# per agent step (2 in its fast setting), the CPU state profile 1. The suite's settings
# (grids/state_suite.yaml) with two updates per agent step, for plain SAC (is the update budget
# what the learner under ProSpec lacks?) and for ProSpec with the planner from 50k env steps
# (grids/state_finger_planner_start.yaml, finger's best so far: 821.3 +- 207.0):
#   scripts/prospec_grid.py run grids/state_finger_budget.yaml --variants sac_utd2
name: state_finger_budget
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [finger_spin]
seeds: [1, 2, 3]
set: [train.total_env_steps=100000, prospec.cycle_distance=latent_mse, sac.updates_per_step=2]
variants:
  sac_utd2: [prospec.planner_enabled=false, prospec.prediction_loss=false, prospec.cycle_loss=false]
  prospec_start50k_utd2: [prospec.planner_start_env_steps=50000]
