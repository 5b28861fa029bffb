# cartpole_swingup from pixels to 100k env steps, ProSpec against ProSpec-NP, the CPU pixel
# profile (issue 25 item 3):  scripts/prospec_grid.py run grids/pixels_cartpole.yaml --jobs 2
# ProSpec's seeds first:      ... --variants prospec
name: pixels_cartpole
obs: pixels
profile: config/profiles/cpu_pixels.yaml
tasks: [cartpole_swingup]
seeds: [1, 2, 3]
# The encoder's and auxiliary heads' rate as these runs had it (the profile's until 2026-12-23)
# augmentation.mode=crop, env.render_size=100: CURL's crop, as these runs ran (the CPU pixel
# profile's until 2026-12-24, when it took DrQ's shift)
set: [augmentation.mode=crop, env.render_size=100,
      sac.encoder_lr=1.0e-4, aux.lr=1.0e-4, train.total_env_steps=100000, train.checkpoint_every_env_steps=5000]
variants:
  prospec: []
  prospec_np: [prospec.planner_enabled=false]
