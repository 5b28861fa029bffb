#!/usr/bin/env bash
# Simulator benchmark (docs/BENCHMARKS.md, "Simulator"): raw in-process agent-steps/s and
# render frames/s (prospec_sim_benchmark), then the mujoco_sim node in lock-step over ROS
# against a responder that answers each observation at once, with and without 84x84 images,
# and the ratio node / raw for the same render setting.
#   usage: scripts/bench_sim.sh            (uses build_dev; BUILD_DIR=... to change)
#   env:   RAW_STEPS (20000) RAW_RENDER_STEPS (1000) NODE_STEPS (5000) NODE_RENDER_STEPS (1000)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# shellcheck disable=SC1091
. scripts/env.sh
BUILD_DIR="${BUILD_DIR:-build_dev}"
RAW_STEPS="${RAW_STEPS:-20000}"
RAW_RENDER_STEPS="${RAW_RENDER_STEPS:-1000}"
NODE_STEPS="${NODE_STEPS:-5000}"
NODE_RENDER_STEPS="${NODE_RENDER_STEPS:-1000}"

if [ ! -f "$BUILD_DIR/devel/setup.sh" ]; then
  echo "bench_sim.sh: $BUILD_DIR/devel/setup.sh missing: build first (targets mujoco_sim," \
       "prospec_sim_responder, prospec_sim_benchmark)" >&2
  exit 1
fi
set +u
# shellcheck disable=SC1091
. "$BUILD_DIR/devel/setup.sh"
set -u
export ROS_PACKAGE_PATH="$PWD:${ROS_PACKAGE_PATH:-}"

echo "== raw, in-process (one process, one core)"
raw="$(nice -n 10 "$BUILD_DIR/devel/lib/prospec/prospec_sim_benchmark" "$RAW_STEPS" \
  "$RAW_RENDER_STEPS")"
echo "$raw"
raw_state="$(awk '/^raw_state_only_agent_steps_per_s/ {print $2}' <<<"$raw")"
raw_render="$(awk '/^raw_render84_agent_steps_per_s/ {print $2}' <<<"$raw")"

# A private master port: other people's roscore on 11311 must not see (or disturb) this.
port=$((12000 + RANDOM % 2000))
export ROS_MASTER_URI="http://localhost:$port"
node_rate() {  # $1 = render true|false, $2 = steps
  nice -n 10 roslaunch -p "$port" prospec sim_benchmark.launch render:="$1" steps:="$2" \
    2>&1 | awk '/^node lock-step:/ {print; found = 1} END {exit !found}'
}

echo "== mujoco_sim node, lock-step over ROS (TCP, localhost) vs a responder node"
line_state="$(node_rate false "$NODE_STEPS")"
echo "state only: $line_state"
line_render="$(node_rate true "$NODE_RENDER_STEPS")"
echo "84x84 rgb:  $line_render"
node_state="$(sed -E 's/.*= ([0-9.]+) agent-steps.*/\1/' <<<"$line_state")"
node_render="$(sed -E 's/.*= ([0-9.]+) agent-steps.*/\1/' <<<"$line_render")"
awk -v ns="$node_state" -v rs="$raw_state" -v nr="$node_render" -v rr="$raw_render" 'BEGIN {
  printf "ratio node/raw, state only: %.1f / %.1f = %.1f%%\n", ns, rs, 100 * ns / rs
  printf "ratio node/raw, 84x84 rgb:  %.1f / %.1f = %.1f%%\n", nr, rr, 100 * nr / rr
}'
