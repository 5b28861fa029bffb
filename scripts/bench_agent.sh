#!/usr/bin/env bash
# Agent node benchmark (docs/studies/ros_loop.md, "Agent node"): agent steps/s of the whole ROS loop
# (lock-step mujoco_sim + prospec_agent, reproducible mode: every step waits for its update)
# against the headless trainer prospec_train on the same config, and observation -> action
# latency with the planner, measured by prospec_agent_latency.
#   scripts/bench_agent.sh [label config overrides...]   (default: the two configs below)
# Uses the build in $PROSPEC_BUILD (default build_dev). Runs niced, one at a time.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/env.sh"
build="${PROSPEC_BUILD:-$PROSPEC_ROOT/build_dev}"
set +u; . "$build/devel/setup.sh"; set -u
bin="$build/devel/lib/prospec"
out=/tmp/prospec_bench_agent
export ROS_MASTER_URI=http://localhost:11511
steps_train="${BENCH_TRAIN_ENV_STEPS:-3000}"  # headless run length (env steps)
warmup="${BENCH_WARMUP:-15}" duration="${BENCH_DURATION:-30}"
# BENCH_PROBE=false: without the probe head (its training is extra work the trainer lacks)
# BENCH_OVERLAP=false: reproducible mode without overlapping updates and simulator steps

run_case() {  # label config overrides...
  local label="$1" config; config="$(realpath "$2")"; shift 2  # nodes run in ~/.ros
  local sets=() list="["
  for o in "$@"; do sets+=(--set "$o"); list+="$o,"; done
  list="${list%,}]"
  rm -rf "$out/$label"
  nice -n 10 "$bin/prospec_train" --config "$config" --out "$out/$label/train" "${sets[@]}" \
    --set train.total_env_steps="$steps_train" --set train.eval_episodes=0 \
    --set train.checkpoint_every_env_steps=0 > "$out/$label.train.log"
  # Steady state: from the end of the first episode (random steps) to the end of the run.
  local headless
  headless=$(awk -F, -v repeat=2 'NR==2{s0=$2; w0=$11} END{printf "%.1f", ($2-s0)/repeat/($11-w0)}' \
    "$out/$label/train/train.csv")
  local ros
  ros=$(nice -n 10 roslaunch -p 11511 "$PROSPEC_ROOT/bench/agent_benchmark.launch" \
    config:="$config" overrides:="$list" run_dir:="$out/$label/ros" warmup:="$warmup" \
    duration:="$duration" probe:="${BENCH_PROBE:-true}" overlap:="${BENCH_OVERLAP:-true}" 2>&1 |
    grep "agent_latency:" || true)
  local rate
  rate=$(sed -n 's/.*: \([0-9.]*\) agent steps\/s.*/\1/p' <<< "$ros")
  echo "[$label] headless prospec_train: $headless agent steps/s"
  echo "[$label] ROS loop: ${ros#agent_latency: }"
  awk -v a="$rate" -v b="$headless" 'BEGIN{if (b > 0) printf "ROS loop / headless: %.1f%%\n", 100*a/b}'
}

mkdir -p "$out"
if [ $# -ge 2 ]; then
  run_case "$@"
else
  # Tiny networks: the ROS overhead per step is largest relative to the work.
  run_case tiny "$PROSPEC_ROOT/test/agent/small_state.yaml" sac.initial_random_env_steps=400
  # Table 14 networks and planner (k=3, t=6) on state, batch 128.
  run_case table14_state_b128 "$PROSPEC_ROOT/config/walker_walk.yaml" env.observation=state \
    sac.batch_size=128 sac.initial_random_env_steps=100
fi
