# Issue 28, cartpole_swingup's gap (ProSpec 855 +- 4 at 100k env steps against BRO's 872 and
# SimbaV2's 861): the update budget, as grids/state_walker_budget.yaml tests it for the walker.
# Same settings as grids/state_suite.yaml (whose cartpole rows are the baseline) but for the
# update count per agent step (cartpole's action repeat 8: 12.5k agent steps, 25k updates):
#   scripts/prospec_grid.py run grids/state_cartpole_budget.yaml
name: state_cartpole_budget
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [cartpole_swingup]
seeds: [1, 2, 3]
set: [train.total_env_steps=100000, prospec.cycle_distance=latent_mse]
variants:
  prospec_utd2: [sac.updates_per_step=2]
