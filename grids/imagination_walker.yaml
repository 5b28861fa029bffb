# Issue 26 on the walker: the decayed latent-consistency term (TD-MPC2's shape, dynamics only),
# which kept cartpole's imagined ranking right on three seeds (docs/studies/planner_value.md, "Three seeds of
# each shape"), against ProSpec without it, on walker_walk and walker_stand from state (the
# state suite's settings). The suite's walker rows come from grids/learning_state.yaml, whose
# cycle distance is the same (latent_mse). Then scripts/planner_check_variants.sh on each final
# checkpoint (and on the weights kept every 10k env steps, checkpoints/<env steps>/), and
# scripts/planner_check_table.py over the seeds:
#   scripts/prospec_grid.py run grids/imagination_walker.yaml --seeds 1
name: imagination_walker
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [walker_walk, walker_stand]
seeds: [1, 2, 3]
set: [train.total_env_steps=100000, prospec.cycle_distance=latent_mse,
      train.checkpoint_every_env_steps=5000, train.keep_checkpoint_every_env_steps=10000]
variants:
  prospec: []
  lc_dynamics_decay: [prospec.latent_consistency_weight=1,
                      prospec.latent_consistency_gradient=dynamics,
                      prospec.latent_consistency_decay=0.5, prospec.latent_consistency_steps=3]
  # grids/imagination_walker_lc.yaml: the term made the cycle loss blow up through the
  # couplings' log-scales (soft clamp at 2); with the clamp at 0.5 the cycle loss and the term
  # both fell, and the imagined next latent came to the no-change error, by 20k env steps
  lc_bound05: [prospec.latent_consistency_weight=1,
               prospec.latent_consistency_gradient=dynamics,
               prospec.latent_consistency_decay=0.5, prospec.latent_consistency_steps=3,
               prospec.flow_scale_bound=0.5]
  # The clamp at 0.5 alone (no term): whether the term or the tighter clamp costs the return
  bound05: [prospec.flow_scale_bound=0.5]
  # ProSpec-NP at the same settings (walker_walk's is grids/learning_state.yaml's, also latent_mse;
  # walker_stand's earlier rows, grids/learning_state_np.yaml, used the projected distance):
  #   scripts/prospec_grid.py run grids/imagination_walker.yaml --tasks walker_stand --variants prospec_np
  prospec_np: [prospec.planner_enabled=false]
