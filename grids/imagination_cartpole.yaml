# Issue 26: does the imagination predict, and the planner's pick pay, when the latent-consistency
# term trains the dynamics only (its gradient kept out of the encoder)? cartpole_swingup from
# state, the state suite's settings (CPU state profile, latent_mse, 100k env steps), so that
# grids/state_suite.yaml's prospec and prospec_np rows are the baselines; then
# scripts/planner_check_variants.sh on each final checkpoint:
#   scripts/prospec_grid.py run grids/imagination_cartpole.yaml
name: imagination_cartpole
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [cartpole_swingup]
seeds: [1, 2, 3]
set: [train.total_env_steps=100000, prospec.cycle_distance=latent_mse]
variants:
  # the term on the dynamics only, every step alike (the gradient routing the one change
  # against issue 10's consistency runs)
  lc_dynamics: [prospec.latent_consistency_weight=1, prospec.latent_consistency_gradient=dynamics]
  # TD-MPC2's shape of it: steps decayed by 0.5, horizon 3, still the dynamics only
  lc_dynamics_decay: [prospec.latent_consistency_weight=1,
                      prospec.latent_consistency_gradient=dynamics,
                      prospec.latent_consistency_decay=0.5, prospec.latent_consistency_steps=3]
  # The walkers' best imagination (grids/imagination_walker.yaml): the decayed term with the
  # couplings' scale clamp at 0.5; weights kept every 10k env steps for prospec_planner_check
  lc_bound05: [prospec.latent_consistency_weight=1,
               prospec.latent_consistency_gradient=dynamics,
               prospec.latent_consistency_decay=0.5, prospec.latent_consistency_steps=3,
               prospec.flow_scale_bound=0.5, train.keep_checkpoint_every_env_steps=10000]
