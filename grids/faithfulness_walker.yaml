# Issue 9's comparison on walker_walk from state (CPU profile), 20k env steps: the code before
# the faithfulness changes, and today's defaults with either cycle distance (the choice the
# paper leaves open). The single-change variants of grids/faithfulness_cartpole.yaml are not
# repeated here: on walker (action repeat 2) a run costs four times a cartpole run's updates.
#   scripts/prospec_grid.py run grids/faithfulness_walker.yaml --jobs 2
# "before" restores the old behaviour with today's keys (walker, action repeat 2): 1000 agent
# steps of exploration = 2000 env steps, the ramp-up over 50k updates = 100k env steps, the
# target encoder every 2 updates, the latent MSE cycle distance.
name: faithfulness_walker
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [walker_walk]
seeds: [1, 2, 3]
set: [train.total_env_steps=20000]
variants:
  before: [sac.initial_random_env_steps=2000, prospec.cycle_rampup_end_env_steps=100000,
           sac.encoder_target_update_every_updates=2, prospec.cycle_distance=latent_mse]
  after_latent_mse: [prospec.cycle_distance=latent_mse]
  after_projected: [prospec.cycle_distance=projected]
