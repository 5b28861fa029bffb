# The DMC-100k suite from state (issue 28): ProSpec, ProSpec-NP and plain SAC, 3 seeds, 100k
# env steps, CPU state profile, on the tasks no committed grid covers with these settings:
#   scripts/prospec_grid.py run grids/state_suite.yaml            (one run at a time)
#   ... --seeds 1 first: every task's three variants before the second seed
# walker_walk's rows come from grids/learning_state.yaml (the same profile, latent_mse cycle
# distance, the same three variants); cartpole_swingup is run again here because its rows in
# grids/learning_state_np.yaml used the projected distance and have no SAC run.
# Cheapest tasks first (cartpole: action repeat 8, 12.5k updates; finger: repeat 2, 50k).
name: state_suite
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [cartpole_swingup, reacher_easy, ball_in_cup_catch, cheetah_run, finger_spin]
seeds: [1, 2, 3]
set: [train.total_env_steps=100000, prospec.cycle_distance=latent_mse]
variants:
  prospec: []
  prospec_np: [prospec.planner_enabled=false]
  sac: [prospec.planner_enabled=false, prospec.prediction_loss=false, prospec.cycle_loss=false]
