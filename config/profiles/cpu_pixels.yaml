# CPU profile for learning from camera images on one or two cores (prospec_train --profile,
# train.launch profile:=cpu_pixels). Table 14 stays the default of config/<task>.yaml; a Table 14
# pixel update is 8-10 s on one core here (batch 512, fp32), days per run. This profile keeps
# Table 14's networks, losses, schedules, k = 3, t = 6, U = 5 and the EMA rates and changes only
# what the CPU needs and the augmentation that learns better under it, each value with its
# reason (docs/studies/pixel_updates.md and pixels_cartpole.md, "Pixel updates in bf16" and "From pixels, cartpole_swingup: the
# CPU pixel profile").
env:
  render_size: 84             # DrQ's frame, shifted below (Table 14 says "random crop"; CURL
                              # renders 100 and crops 84). The simulator must render 84 too:
                              # train.launch's render_size follows profile auto (with this
                              # file given as profile:=, add render_size:=84)
augmentation:
  mode: shift                 # DrQ's 4-pixel shift (pad 4, crop 84) in place of CURL's
                              # 100-to-84 crop: SAC alone at 50k 332.9 +- 7.1 against 174.1 +- 80.1,
                              # ProSpec at 100k 570.1 / 554.8 against the crop's 338.1 (and 417.8
                              # at 90k), 2 seeds each (grids/pixels_cartpole_augment_batch.yaml,
                              # pixels_cartpole_shift.yaml, pixels_cartpole_lr.yaml)
system:
  encoder_precision: bf16     # fp32 weights, bf16 convolutions and fc: 2.2-2.4x faster SAC
                              # pixel updates where the CPU has native bf16 (falls back to fp32
                              # with a one-line note where it has not)
  encoder_channels_last: true # oneDNN's native layout: another ~10 % at batch 128
sac:
  batch_size: 128             # Table 14: 512 (4x the compute per update)
  encoder_micro_batch: 0      # bf16 channels-last is as fast in one pass as in chunks of 64
  grad_clip_norm: 10          # the authors' release clips at 10 (the paper says nothing); the
                              # unclipped CPU run of issue 10 collapsed after a critic-loss spike
  actor_lr: 1.0e-3            # CURL's DMC rate (Table 14: 1e-4): the smaller batch takes 4x
  critic_lr: 1.0e-3           #   fewer samples per update
  alpha_lr: 1.0e-3
  encoder_lr: 1.0e-3          # Table 14: 1e-4. At 1e-4 beside the critic's 1e-3 ProSpec sat at
                              # 200-275 from 40k env steps (252 at 100k); at 1e-3 (DrQ's, CURL's:
                              # the critic moves the encoder at its own rate) 250-390 over
                              # 20k-75k and 437-518 at 80k-90k, no collapse (cartpole, seed 1;
                              # grids/pixels_cartpole_lr.yaml). The ROS run that collapsed at 28k
                              # had 1e-3 without the clip and the state profile's networks
aux:
  lr: 1.0e-3                  # with the encoder it shapes (same runs)
train:
  eval_every_env_steps: 5000  # the 25k and 50k returns measured, not interpolated
  eval_episodes: 5            # Table 14: 10 (each evaluation runs them twice: policy, planner)
