# Which committed rows each table of docs/RESULTS.md (and the README's copies) comes from:
#   scripts/results_tables.py --write docs/RESULTS.md README.md   (--check: the CTest)
# Paths are relative to the repository. A grid's summary.csv is prospec_grid.py's; a seed counts
# once its last evaluation is at or past end_env_steps (imagination_table.py's rule). A summary
# or run archive that is not there yet gives "not yet run", so a grid's rows show up here as
# soon as scripts/snapshot_results.sh has put them in docs/results.
end_env_steps: 100000
anchors: docs/results/anchors.csv

# DMC-100k from state: our three agents per task, against the paper (from pixels) and the best
# state agents' released logs.
state:
  tasks:
    finger_spin: docs/results/state_suite_summary.csv
    cartpole_swingup: docs/results/state_suite_summary.csv
    reacher_easy: docs/results/state_suite_summary.csv
    cheetah_run: docs/results/state_suite_summary.csv
    walker_walk: docs/results/learning_state_summary.csv
    ball_in_cup_catch: docs/results/state_suite_summary.csv
  agents: {ProSpec: prospec, ProSpec-NP: prospec_np, SAC: sac}
  anchors: [ProSpec (paper), SimbaV2, MR.Q, BRO, SAC (SimbaV2 logs)]
  best: [SimbaV2, MR.Q, BRO]     # the README's "best state agent": the highest of these
  # One setting changed for one task, the rest as the suite ran (each grid's file says why).
  settings:
    - {task: cartpole_swingup, agent: ProSpec, setting: 2 updates per agent step,
       summary: docs/results/state_cartpole_budget_summary.csv, variant: prospec_utd2}
    - {task: walker_walk, agent: ProSpec, setting: 2 updates per agent step,
       summary: docs/results/state_walker_budget_summary.csv, variant: prospec_utd2}
    - {task: walker_walk, agent: ProSpec, setting: networks 512 wide,
       summary: docs/results/state_walker_width_summary.csv, variant: prospec_w512}
    - {task: finger_spin, agent: ProSpec, setting: the planner from 50k env steps on,
       summary: docs/results/state_finger_planner_start_summary.csv, variant: prospec_start50k}
    - {task: finger_spin, agent: SAC, setting: 2 updates per agent step,
       summary: docs/results/state_finger_budget_summary.csv, variant: sac_utd2}
    - {task: cheetah_run, agent: ProSpec, setting: action repeat 2,
       summary: docs/results/state_cheetah_repeat_summary.csv, variant: prospec}
    - {task: cheetah_run, agent: ProSpec, setting: action repeat 2 and 512 wide,
       summary: docs/results/state_cheetah_width_summary.csv, variant: prospec_w512}

# DMC-100k from pixels under the CPU pixel profile; a task without a grid here is "not yet run".
pixels:
  tasks:
    finger_spin: null
    cartpole_swingup: {summary: docs/results/pixels_cartpole_shift_summary.csv,
                       runs: docs/results/pixels_cartpole_shift_runs}
    reacher_easy: {summary: docs/results/pixels_suite_summary.csv,
                   runs: docs/results/pixels_suite_runs}
    cheetah_run: null
    walker_walk: {summary: docs/results/pixels_walker_summary.csv,
                  runs: docs/results/pixels_walker_runs}
    ball_in_cup_catch: {summary: docs/results/pixels_suite_summary.csv,
                        runs: docs/results/pixels_suite_runs}
  agents: {ProSpec: prospec, ProSpec-NP: prospec_np}
  curves: [docs/results/pixels_cartpole_shift_cartpole_swingup.png,
           docs/results/pixels_walker_walker_walk.png,
           docs/results/pixels_suite_reacher_easy.png,
           docs/results/pixels_suite_ball_in_cup_catch.png]

# walker_walk from state, the paper's ablations (Table 3) at 100k env steps.
ablation:
  summary: docs/results/learning_state_summary.csv
  task: walker_walk
  variants: {ProSpec: prospec, ProSpec-NP: prospec_np, ProSpec-NC: prospec_nc,
             ProSpec-MLP: prospec_mlp, SAC: sac}

# What the planner's pick is worth: scripts/imagination_table.py's spec, its columns in short.
planner_pick: docs/results/imagination_tables.yaml

# Run times (readme: true, also in the README): wall time per finished run (status.json) and seconds per agent step (the median of
# train.csv's episode rows), as the runs ran (one or two runs on the 2 cores, beside other work).
run_times:
  - {what: "walker_walk from state, ProSpec", runs: docs/results/imagination_walker_runs,
     task: walker_walk, variant: prospec, readme: true}
  - {what: "walker_walk from state, ProSpec, 2 updates per step", task: walker_walk,
     runs: docs/results/state_walker_budget_runs, variant: prospec_utd2}
  - {what: "cartpole_swingup from state, ProSpec", runs: docs/results/state_suite_runs,
     task: cartpole_swingup, variant: prospec}
  - {what: "cartpole_swingup from pixels, ProSpec", runs: docs/results/pixels_cartpole_shift_runs,
     task: cartpole_swingup, variant: prospec, readme: true}
  - {what: "cartpole_swingup from pixels, ProSpec-NP", runs: docs/results/pixels_cartpole_shift_runs,
     task: cartpole_swingup, variant: prospec_np}
  - {what: "walker_walk from pixels, ProSpec", runs: docs/results/pixels_walker_runs,
     task: walker_walk, variant: prospec, readme: true}
  - {what: "walker_walk from pixels, ProSpec-NP", runs: docs/results/pixels_walker_runs,
     task: walker_walk, variant: prospec_np}
# walker_walk from pixels, before its rows exist: its agent steps at cartpole's measured time
# per pixel step (the same networks, batch and one update per agent step); an estimate, said so.
pixel_walker_estimate: {from: "cartpole_swingup from pixels, ProSpec", agent_steps: 50000,
                        label: "the cartpole ProSpec pixel runs'"}

# The main job through ROS: its progress lines' median rate once learning runs (a few minutes
# of a fresh train_walker.launch, docs/results/ros_walker_step/README.md), projected to 100k.
ros_walker_rate: {file: docs/results/ros_walker_step/after_one_arena.txt, action_repeat: 2,
                  total_env_steps: 100000,
                  what: "walker_walk from pixels, ProSpec, through train_walker.launch: its first minutes of learning"}

# The pixel control of the pick (grids/pixels_cartpole_pick.yaml).
pick_control: {grid: grids/pixels_cartpole_pick.yaml, summary: docs/results/pixels_cartpole_pick_summary.csv,
               task: cartpole_swingup, end_env_steps: 30000, at: [25000, 30000],
               variants: {prospec: "ProSpec (the pick by CQ)", random_pick: "random-pick (one of the same k at random)",
                          prospec_np: "ProSpec-NP (the policy alone)"}}

# Raw benchmark outputs.
speed:
  updates: docs/results/pixel_precision_bench.txt
  state_parts: docs/results/state_update_parts.txt
  acting: docs/results/acting_planner_k32.txt
  ros_loop: docs/results/issue29_bench_before_after.txt
  step_profiles: docs/results/step_profile_*.txt
  simulator: docs/results/sim_throughput_tasks.csv
  streams: docs/results/streams_n.csv
  realtime: docs/results/realtime_latency.csv

soak:
  - {run: "the pair at SCHED_RR (chrt -r 10)", summary: docs/soak_issue12/summary.json}
  - {run: "the pair time-shared (nice -5)", summary: docs/soak_issue12/loaded_nice/summary.json}
