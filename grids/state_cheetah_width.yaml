# Issue 28, cheetah_run's remaining shortfall: at action repeat 2 (SimbaV2's and MR.Q's, twice
# Table 14's updates per 100k env steps) ProSpec under the CPU state profile ends at 522 +- 68
# (2 seeds, grids/state_cheetah_repeat.yaml) against SimbaV2's 642 and MR.Q's 648. What is left
# of the anchors' settings is the networks: the profile's actor and critic MLPs are 256 wide
# (Table 14 / CURL: 1024; SimbaV2: residual 512 with LayerNorm). The same grid with the actor's,
# critic's and state encoder's width at 512, nothing else changed:
#   scripts/prospec_grid.py run grids/state_cheetah_width.yaml --seeds 1
name: state_cheetah_width
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [cheetah_run]
seeds: [1, 2, 3]
set: [train.total_env_steps=100000, prospec.cycle_distance=latent_mse, env.action_repeat=2]
variants:
  prospec_w512: [network.hidden_dim=512, network.state_hidden_dim=512]
