# Issue 10's learning evidence from state at the paper's budget (100k env steps), CPU profile:
#   scripts/prospec_grid.py run grids/learning_state.yaml --jobs 2
# walker_walk gets every ablation; grids/learning_state_np.yaml has cartpole and walker_stand.
name: learning_state
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [walker_walk]
seeds: [1, 2, 3]
# The cycle distance named so that every run of the grid has the same one (the default since
# issue 9; a run keeps what it started with when resumed).
set: [train.total_env_steps=100000, prospec.cycle_distance=latent_mse]
variants:
  prospec: []
  prospec_np: [prospec.planner_enabled=false]
  prospec_nc: [prospec.cycle_loss=false]
  prospec_mlp: [prospec.dynamics=mlp, prospec.cycle_loss=false]
  sac: [prospec.planner_enabled=false, prospec.prediction_loss=false, prospec.cycle_loss=false]
