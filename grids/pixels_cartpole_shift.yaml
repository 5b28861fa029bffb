# Issue 25 item 3 with the augmentation that SAC alone found better: cartpole_swingup from pixels
# to 100k env steps, ProSpec against ProSpec-NP, the CPU pixel profile with DrQ's 4-pixel shift of
# an 84x84 render in place of CURL's 100-to-84 crop (grids/pixels_cartpole_augment_batch.yaml: SAC
# alone at 50k, shift 332.9 +- 7.1 against crop 174.1 +- 80.1, 2 seeds each).
#   scripts/prospec_grid.py run grids/pixels_cartpole_shift.yaml --variants prospec   (seeds first)
name: pixels_cartpole_shift
obs: pixels
profile: config/profiles/cpu_pixels.yaml
tasks: [cartpole_swingup]
seeds: [1, 2, 3]
set: [augmentation.mode=shift, env.render_size=84, train.total_env_steps=100000,
      train.checkpoint_every_env_steps=5000]
variants:
  prospec: []
  prospec_np: [prospec.planner_enabled=false]
