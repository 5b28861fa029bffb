# Does bf16 learn as fp32 does? cartpole_swingup from pixels to 30k env steps, the CPU pixel
# profile with its bf16 encoder against the same profile in fp32 (the fp32 default path:
# NCHW, micro-batches of 64), 2 seeds (issue 25 item 1):
#   scripts/prospec_grid.py run grids/pixels_precision_cartpole.yaml --jobs 2
name: pixels_precision_cartpole
obs: pixels
profile: config/profiles/cpu_pixels.yaml
tasks: [cartpole_swingup]
seeds: [1, 2]
# The encoder's and auxiliary heads' rate as these runs had it (the profile's until 2026-12-23)
# augmentation.mode=crop, env.render_size=100: CURL's crop, as these runs ran (the CPU pixel
# profile's until 2026-12-24, when it took DrQ's shift)
set: [augmentation.mode=crop, env.render_size=100,
      sac.encoder_lr=1.0e-4, aux.lr=1.0e-4, train.total_env_steps=30000, train.checkpoint_every_env_steps=5000]
variants:
  bf16: []
  fp32: [system.encoder_precision=fp32, system.encoder_channels_last=false,
         sac.encoder_micro_batch=64]
