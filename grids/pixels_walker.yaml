# The main job's task: walker_walk from pixels to 100k env steps (50k agent steps at action
# repeat 2), ProSpec against ProSpec-NP, the CPU pixel profile (DrQ's shift of an 84 render,
# batch 128, bf16 encoder), three seeds each. A run is longer than a session: it checkpoints
# every 5k env steps with its replay and resumes from there (on a machine that kept runs/).
#   scripts/prospec_grid.py run grids/pixels_walker.yaml --variants prospec --seeds 1
name: pixels_walker
obs: pixels
profile: config/profiles/cpu_pixels.yaml
tasks: [walker_walk]
seeds: [1, 2, 3]
set: [train.total_env_steps=100000, train.checkpoint_every_env_steps=5000]
variants:
  prospec: []
  prospec_np: [prospec.planner_enabled=false]
