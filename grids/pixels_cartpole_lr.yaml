# Issue 25, the plateau (docs/studies/pixels_cartpole.md, "From pixels, cartpole_swingup"): the CPU pixel
# profile's ProSpec run stalls at 200-275 from 40k env steps. Its encoder learns at 1e-4 while the
# critic and actor learn at 1e-3; in DrQ and CURL the critic's loss moves the encoder at the
# critic's rate (1e-3 on cartpole). These runs change the encoder's rate (and the auxiliary
# heads', which shape the same encoder) and nothing else, gradient clipping at 10 kept:
#   scripts/prospec_grid.py run grids/pixels_cartpole_lr.yaml --variants prospec_enc1e3
# The SAC pair separates the rate from ProSpec's auxiliary losses (planner and losses off).
name: pixels_cartpole_lr
obs: pixels
profile: config/profiles/cpu_pixels.yaml
tasks: [cartpole_swingup]
seeds: [1, 2, 3]
# augmentation.mode=crop, env.render_size=100: CURL's crop, as these runs ran (the CPU pixel
# profile's until 2026-12-24, when it took DrQ's shift)
set: [augmentation.mode=crop, env.render_size=100,
      train.total_env_steps=100000, train.checkpoint_every_env_steps=5000]
variants:
  prospec_enc1e3: [sac.encoder_lr=1.0e-3, aux.lr=1.0e-3]
  # The rate is the CPU pixel profile's since 2026-12-23: with the line above, issue 25's
  # ProSpec / ProSpec-NP evidence pair (3 seeds each, 100k env steps)
  prospec_np_enc1e3: [sac.encoder_lr=1.0e-3, aux.lr=1.0e-3, prospec.planner_enabled=false]
  # train.csv's grad_norm showed the clip at 10 binding 5-16x from 10k env steps on (the critic,
  # encoder and auxiliary gradients clipped together): the same without the clip
  prospec_enc1e3_noclip: [sac.encoder_lr=1.0e-3, aux.lr=1.0e-3, sac.grad_clip_norm=0]
  sac_enc1e4: [prospec.planner_enabled=false, prospec.prediction_loss=false, prospec.cycle_loss=false]
  sac_enc1e3: [prospec.planner_enabled=false, prospec.prediction_loss=false, prospec.cycle_loss=false, sac.encoder_lr=1.0e-3]
