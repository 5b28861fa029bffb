# Issue 26, why the latent-consistency term breaks the walker's imagination (docs/studies/imagination.md,
# "Imagination against what followed": 28-54x worse than "nothing changes" at 20k env steps,
# aux_loss 30x ProSpec's from 10k on and 74211 at 91k): the first 20k env steps of
# imagination_walker's lc_dynamics_decay run again with train.csv's per-term columns
# (pred_loss, cycle_loss, latent_consistency, aux_grad_norm), and the changes that test each
# explanation, one at a time:
#   scripts/prospec_grid.py run grids/imagination_walker_lc.yaml --variants lc_dynamics_decay
name: imagination_walker_lc
obs: state
profile: config/profiles/cpu_state.yaml
tasks: [walker_walk]
seeds: [1]
set: [train.total_env_steps=20000, prospec.cycle_distance=latent_mse,
      train.checkpoint_every_env_steps=5000, train.keep_checkpoint_every_env_steps=10000,
      prospec.latent_consistency_weight=1, prospec.latent_consistency_gradient=dynamics,
      prospec.latent_consistency_decay=0.5, prospec.latent_consistency_steps=3]
variants:
  lc_dynamics_decay: []
  # The same 20k env steps without the term (imagination_walker's prospec), for the per-term
  # columns it lacks
  no_lc: [prospec.latent_consistency_weight=0]
  # The term's run showed the cycle loss (not the term) blowing up at 10-11k env steps (0.8 ->
  # 87, auxiliary gradient norm 2 -> 232): fitting the real transitions pushes the couplings'
  # log-scales up, and the inverse chain of eq. 10, started off W's row space, amplifies its
  # error by exp(-s) per step. A tighter soft clamp on the log-scales (exp(0.5) = 1.65x per
  # coupling instead of exp(2) = 7.4x):
  lc_bound05: [prospec.flow_scale_bound=0.5]
  # ... or the auxiliary gradients clipped at 10 (the release's clip; this clips the critic too)
  lc_clip10: [sac.grad_clip_norm=10]
  # ... or the term's gradient reaching the encoder too, so that the representation can become
  # one the flow predicts (its couplings are elementwise in W's rotated coordinates)
  lc_encoder: [prospec.latent_consistency_gradient=encoder]
