# Issue 26's table per task (docs/studies/imagination.md, "Issue 26's tables"): which committed rows each
# figure comes from. Returns: a grid's summary.csv (seeds that reached 100k env steps). Checks:
# prospec_planner_check summaries in `checks`, each at a 100k checkpoint; imagination = the
# position checks (--probe-episodes 16, value rollouts cut to one step) or, where none ran, a
# pick check's own latent columns; pick = k = 3, t = 6 as the run planned; critic = t = 0 on the
# same weights.  scripts/imagination_table.py docs/results/imagination_tables.yaml
checks: docs/results/planner_check_issue26
end_env_steps: 100000
tasks:
  cartpole_swingup:
    ProSpec-NP:
      returns: {summary: docs/results/state_suite_summary.csv, variant: prospec_np}
    ProSpec:
      returns: {summary: docs/results/state_suite_summary.csv, variant: prospec}
      imagination: [cartpole_s1_100k_t6, cartpole_prospec_s3_100k_t6]
      pick: [cartpole_s1_100k_t6, cartpole_prospec_s3_100k_t6]
      critic: [cartpole_s1_100k_t0]
    lc_dynamics_decay:
      returns: {summary: docs/results/imagination_cartpole_summary.csv, variant: lc_dynamics_decay}
      imagination: [cartpole_lc_dynamics_decay_s1_100k_t6, cartpole_lc_dynamics_decay_s2_100k_t6,
                    cartpole_lc_dynamics_decay_s3_100k_t6]
      pick: [cartpole_lc_dynamics_decay_s1_100k_t6, cartpole_lc_dynamics_decay_s2_100k_t6,
             cartpole_lc_dynamics_decay_s3_100k_t6]
      critic: [cartpole_lc_dynamics_decay_s1_100k_t0, cartpole_lc_dynamics_decay_s2_100k_t0,
               cartpole_lc_dynamics_decay_s3_100k_t0]
    lc_bound05:
      returns: {summary: docs/results/imagination_cartpole_summary.csv, variant: lc_bound05}
      imagination: [cartpole_lc_bound05_s1_100k_t6, cartpole_lc_bound05_s2_100k_t6,
                    cartpole_lc_bound05_s3_100k_t6]
      pick: [cartpole_lc_bound05_s1_100k_t6, cartpole_lc_bound05_s2_100k_t6,
             cartpole_lc_bound05_s3_100k_t6]
      critic: [cartpole_lc_bound05_s1_100k_t0, cartpole_lc_bound05_s2_100k_t0,
               cartpole_lc_bound05_s3_100k_t0]
  walker_walk:
    ProSpec-NP:
      returns: {summary: docs/results/learning_state_summary.csv, variant: prospec_np}
    ProSpec:
      # returns: grids/learning_state.yaml's three seeds; checks: grids/imagination_walker.yaml's
      # ProSpec seed 1 (the same settings, another run: 382.0 at 100k, 943-965 at 80-95k)
      returns: {summary: docs/results/learning_state_summary.csv, variant: prospec}
      imagination: [walker_prospec_s1_100k_t6]
      pick: [walker_prospec_s1_100k_t6]
    ProSpec, 2 updates per step:
      returns: {summary: docs/results/state_walker_budget_summary.csv, variant: prospec_utd2}
      imagination: [position_walker_walk_prospec_utd2_s1_100000]
    lc_bound05:
      returns: {summary: docs/results/imagination_walker_summary.csv, variant: lc_bound05}
      imagination: [walker100000_lc_bound05_t6, position_walker_walk_lc_bound05_s2_100000,
                    position_walker_walk_lc_bound05_s3_100000]
      pick: [walker100000_lc_bound05_t6, walker_walk_lc_bound05_s2_kept100k_t6,
             walker_walk_lc_bound05_s3_kept100k_t6]
      critic: [walker_walk_lc_bound05_s2_kept100k_t0, walker_walk_lc_bound05_s3_kept100k_t0]
  walker_stand:
    ProSpec-NP:
      returns: {summary: docs/results/imagination_walker_summary.csv, variant: prospec_np}
    ProSpec:
      returns: {summary: docs/results/imagination_walker_summary.csv, variant: prospec}
      imagination: [position_walker_stand_prospec_s1_100000, position_walker_stand_prospec_s2_100000,
                    position_walker_stand_prospec_s3_100000]
      pick: [walker_stand_prospec_s1_100k_t6, walker_stand_prospec_s2_kept100k_t6,
             walker_stand_prospec_s3_kept100k_t6]
    lc_bound05:
      returns: {summary: docs/results/imagination_walker_summary.csv, variant: lc_bound05}
      imagination: [position_walker_stand_lc_bound05_s1_100000, position_walker_stand_lc_bound05_s2_100000,
                    position_walker_stand_lc_bound05_s3_100000]
      pick: [walker_stand_lc_bound05_s1_kept100k_t6, walker_stand_lc_bound05_s2_kept100k_t6,
             walker_stand_lc_bound05_s3_kept100k_t6]
      critic: [walker_stand_lc_bound05_s1_kept100k_t0, walker_stand_lc_bound05_s2_kept100k_t0,
               walker_stand_lc_bound05_s3_kept100k_t0]
