# Issue 28, walker_walk's remaining suspect: ProSpec under the CPU state profile ends at
# 930 +- 23 (grids/learning_state.yaml, 3 seeds) against SimbaV2's 962 and BRO's 963; two updates
# per agent step did not close it (grids/state_walker_budget.yaml: 924.8 +- 40.7). What is left
# of the anchors' settings is the networks: the profile's actor, critic and state encoder are
# 256 wide (Table 14 / CURL: 1024; SimbaV2: residual 512 with LayerNorm). The same settings as
# learning_state.yaml's prospec rows with the width at 512, nothing else changed (as
# grids/state_cheetah_width.yaml did for cheetah_run):
#   scripts/prospec_grid.py run grids/state_walker_width.yaml
name: state_walker_width
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [walker_walk]
seeds: [1, 2, 3]
set: [train.total_env_steps=100000, prospec.cycle_distance=latent_mse]
variants:
  prospec_w512: [network.hidden_dim=512, network.state_hidden_dim=512]
