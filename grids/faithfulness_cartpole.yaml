# Issue 9's comparison on a small budget: the code before the faithfulness changes against
# them, cartpole_swingup from state (CPU profile), 30k env steps:
#   scripts/prospec_grid.py run grids/faithfulness_cartpole.yaml --jobs 2
# "before" restores the old behaviour with today's keys (cartpole, action repeat 8): 1000
# agent steps of exploration = 8000 env steps, the ramp-up over 50k updates = 400k env steps,
# the target encoder every 2 updates, the latent MSE cycle distance. Each "*_alone" variant is
# "before" with one of the four changes made; "after_projected" has all four (today's defaults).
name: faithfulness_cartpole
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [cartpole_swingup]
seeds: [1, 2, 3]
set: [train.total_env_steps=30000]
variants:
  before: [sac.initial_random_env_steps=8000, prospec.cycle_rampup_end_env_steps=400000,
           sac.encoder_target_update_every_updates=2, prospec.cycle_distance=latent_mse]
  rampup_alone: [sac.initial_random_env_steps=8000, sac.encoder_target_update_every_updates=2,
                 prospec.cycle_distance=latent_mse]
  targets_alone: [sac.initial_random_env_steps=8000, prospec.cycle_rampup_end_env_steps=400000,
                  prospec.cycle_distance=latent_mse]
  explore_alone: [prospec.cycle_rampup_end_env_steps=400000,
                  sac.encoder_target_update_every_updates=2, prospec.cycle_distance=latent_mse]
  distance_alone: [sac.initial_random_env_steps=8000, prospec.cycle_rampup_end_env_steps=400000,
                   sac.encoder_target_update_every_updates=2]
  after_latent_mse: [prospec.cycle_distance=latent_mse]
  after_projected: [prospec.cycle_distance=projected]
