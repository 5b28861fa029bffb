# Issue 28, finger_spin's late start: ProSpec's three seeds began to score 10-25k env steps after
# ProSpec-NP's (at 25k: 11 / 11 / 0 against 513 / 378 / 495; grids/state_suite.yaml), and
# ProSpec-NP differs from ProSpec only in acting by the policy's own draw. The same settings with
# the policy collecting the data until prospec.planner_start_env_steps, the planner after it;
# 50k = the cycle loss's ramp-up end (Table 14's i_end), when the model's loss reaches its weight:
#   scripts/prospec_grid.py run grids/state_finger_planner_start.yaml --seeds 1
name: state_finger_planner_start
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [finger_spin]
seeds: [1, 2, 3]
set: [train.total_env_steps=100000, prospec.cycle_distance=latent_mse]
variants:
  prospec_start50k: [prospec.planner_start_env_steps=50000]
