# prospec.latent_consistency_weight on walker_walk from state (CPU profile, 20k env steps, as
# grids/faithfulness_walker.yaml, whose after_latent_mse variant is this grid's prospec), then
# prospec_planner_check on each final checkpoint:
#   scripts/prospec_grid.py run grids/latent_consistency_walker.yaml --jobs 2
name: latent_consistency_walker
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [walker_walk]
seeds: [1, 2, 3]
set: [train.total_env_steps=20000, prospec.cycle_distance=latent_mse]
variants:
  prospec: []
  consistency_1: [prospec.latent_consistency_weight=1]
