# Issue 26 item 5: the best imagination variant from state (lc_bound05: the decayed
# latent-consistency term on the dynamics only, horizon 3, the couplings' scale clamp at 0.5;
# walker_stand's imagined body within 0.1 m at the first step, docs/studies/imagination.md "Where the
# imagination puts the walker") on cartpole_swingup from pixels to 30k env steps, against the
# paper's objective under the same pixel settings. The paper's arm is grids/pixels_cartpole_shift.yaml's
# ProSpec (same profile, shift, render 84; its seeds' first 30k env steps), so only the variant runs:
#   scripts/prospec_grid.py run grids/pixels_cartpole_lc.yaml
name: pixels_cartpole_lc
obs: pixels
profile: config/profiles/cpu_pixels.yaml
tasks: [cartpole_swingup]
seeds: [1, 2]
set: [augmentation.mode=shift, env.render_size=84, train.total_env_steps=30000,
      train.checkpoint_every_env_steps=5000, train.keep_checkpoint_every_env_steps=10000]
variants:
  lc_bound05: [prospec.latent_consistency_weight=1,
               prospec.latent_consistency_gradient=dynamics,
               prospec.latent_consistency_decay=0.5, prospec.latent_consistency_steps=3,
               prospec.flow_scale_bound=0.5]
