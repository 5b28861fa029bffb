# What the planner's pick adds from pixels: cartpole_swingup from pixels to 30k env steps,
# ProSpec (the pick by CQ, eq. 32), ProSpec-NP (the policy alone) and random-pick (one of the
# same k candidates, uniformly: prospec.planner_pick=random, all else equal), five seeds each,
# the CPU pixel profile, one binary (the commit the table names). A run is ~40 min on a core, so
# each ends within a session and its rows are archived (snapshot_results.sh) and restored on
# the next machine (prospec_grid.py restore).
#   scripts/prospec_grid.py run grids/pixels_cartpole_pick.yaml --jobs 1
# Binary: prospec_train built at commit 8b6bcce (its learning code is every later run's until it
# changes; rebuild that commit for the rest of the grid, or rerun every seed with a new one).
# ProSpec and ProSpec-NP seeds 1-3 are the 100k grid pixels_cartpole_shift's first 30k env
# steps where a run here gives the same rows (seed 1 of each, rerun with this binary, did to the
# last digit): `scripts/prospec_grid.py restore grids/pixels_cartpole_pick.yaml
# docs/results/pixels_cartpole_shift_runs --first-part`; the two whose evaluations a resume
# shifted (ProSpec s3, ProSpec-NP s1) are run here.
name: pixels_cartpole_pick
obs: pixels
profile: config/profiles/cpu_pixels.yaml
tasks: [cartpole_swingup]
seeds: [1, 2, 3, 4, 5]
set: [train.total_env_steps=30000, train.checkpoint_every_env_steps=5000]
variants:
  prospec: []
  prospec_np: [prospec.planner_enabled=false]
  random_pick: [prospec.planner_pick=random]
