# Issue 28, cheetah_run's shortfall (546 / 556 at 100k against SimbaV2's 642 and MR.Q's 648):
# Table 14 gives cheetah action repeat 4 (25k agent steps, 25k updates in 100k env steps);
# SimbaV2 and MR.Q run it at repeat 2 (50k updates). The same CPU state profile and settings as
# grids/state_suite.yaml, only the action repeat changed:
#   scripts/prospec_grid.py run grids/state_cheetah_repeat.yaml --seeds 1
name: state_cheetah_repeat
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [cheetah_run]
seeds: [1, 2, 3]
set: [train.total_env_steps=100000, prospec.cycle_distance=latent_mse, env.action_repeat=2]
variants:
  prospec: []
