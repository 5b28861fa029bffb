# ProSpec against ProSpec-NP on cartpole_swingup and walker_stand from state, 100k env steps,
# CPU profile (issue 10):  scripts/prospec_grid.py run grids/learning_state_np.yaml --jobs 2
name: learning_state_np
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [cartpole_swingup, walker_stand]
seeds: [1, 2, 3]
# This grid began before issue 9 made latent_mse the default: its runs keep the distance they
# started with, so the ones still to start take the same.
set: [train.total_env_steps=100000, prospec.cycle_distance=projected]
variants:
  prospec: []
  prospec_np: [prospec.planner_enabled=false]
