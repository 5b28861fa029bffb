# Does the planner help once imagined latents are asked to lie on the encoder's latents?
# prospec.latent_consistency_weight (docs/algorithm.md sec. 2, not in the paper) against the
# default, cartpole_swingup from state with the CPU profile, 30k env steps (as
# grids/faithfulness_cartpole.yaml), then prospec_planner_check on each final checkpoint:
#   scripts/prospec_grid.py run grids/latent_consistency_cartpole.yaml --jobs 2
name: latent_consistency_cartpole
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [cartpole_swingup]
seeds: [1, 2, 3]
set: [train.total_env_steps=30000, prospec.cycle_distance=latent_mse]
variants:
  prospec: []
  consistency_1: [prospec.latent_consistency_weight=1]
