# Issue 28, walker_walk's gap (ProSpec 930 +- 23 at 100k env steps against SimbaV2's 962 and
# BRO's 963): the update budget. The anchors take 2 or more updates per agent step (SimbaV2 and
# BRO's fast setting: 2); the CPU state profile takes 1. Same settings as grids/learning_state.yaml
# (whose prospec rows are the baseline) but for the update count per agent step:
#   scripts/prospec_grid.py run grids/state_walker_budget.yaml
name: state_walker_budget
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [walker_walk]
seeds: [1, 2, 3]
set: [train.total_env_steps=100000, prospec.cycle_distance=latent_mse]
variants:
  prospec_utd2: [sac.updates_per_step=2]
