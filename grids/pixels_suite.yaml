# Issue 25 item 5: more DMC-100k tasks from pixels with the CPU pixel profile as it stands
# (DrQ's shift of an 84 render, batch 128, bf16 encoder), ProSpec seed 1 first. Action repeat 4:
# 25k updates per run to 100k env steps, ~4.7 h of one core at 0.67 s per agent step, so a run
# spans sessions and resumes from its 5k-step checkpoints (kept only where the machine keeps runs/).
#   scripts/prospec_grid.py run grids/pixels_suite.yaml --variants prospec --seeds 1
name: pixels_suite
obs: pixels
profile: config/profiles/cpu_pixels.yaml
tasks: [reacher_easy, ball_in_cup_catch]
seeds: [1, 2, 3]
set: [train.total_env_steps=100000, train.checkpoint_every_env_steps=5000]
variants:
  prospec: []
  prospec_np: [prospec.planner_enabled=false]
