# Issue 25, the stall (docs/studies/pixels_cartpole.md, "The plateau"): from state the same SAC schedule
# (discount, critic EMA, action repeat 8, 12.5k updates, batch 128) reaches 813 by 20k env steps,
# so what holds the pixel agents at 200-550 is learning from pixels. Two suspects, one change each
# against SAC alone under the CPU pixel profile (encoder at 1e-3, planner and ProSpec losses off:
# the cheapest agent that shows the stall, 0.2 s per update), to 50k env steps:
#   scripts/prospec_grid.py run grids/pixels_cartpole_augment_batch.yaml --seeds 1
# - the augmentation: CURL's random 100-to-84 crop (the profile's; CURL reaches 582 at 100k)
#   against DrQ's 4-pixel shift (DrQ renders 84x84, pads 4 and crops 84 back; 759 at 100k);
# - the batch: 128 (the profile's) against Table 14's and DrQ's 512 (4x the encoder's samples
#   per update, ~3.5x its time). With the shift, which won the first comparison (2 seeds each at
#   50k), the batch arm that decides the pixel profile's batch is sac_shift_b512:
#   scripts/prospec_grid.py run grids/pixels_cartpole_augment_batch.yaml --variants sac_shift_b512
name: pixels_cartpole_augment_batch
obs: pixels
profile: config/profiles/cpu_pixels.yaml
tasks: [cartpole_swingup]
seeds: [1, 2]
# augmentation.mode=crop, env.render_size=100: CURL's crop, as these runs ran (the CPU pixel
# profile's until 2026-12-24, when it took DrQ's shift)
set: [augmentation.mode=crop, env.render_size=100,
      train.total_env_steps=50000, train.checkpoint_every_env_steps=5000,
      prospec.planner_enabled=false, prospec.prediction_loss=false, prospec.cycle_loss=false]
variants:
  sac_crop: []
  sac_shift: [augmentation.mode=shift, env.render_size=84]
  sac_crop_b512: [sac.batch_size=512]
  sac_shift_b512: [augmentation.mode=shift, env.render_size=84, sac.batch_size=512]
