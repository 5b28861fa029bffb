#!/usr/bin/env bash
# Simulator benchmark (docs/studies/simulator.md, "Simulator"): raw in-process agent-steps/s and
# render frames/s (prospec_sim_benchmark), then the mujoco_sim node in lock-step over ROS
# against a responder that answers each observation at once, with and without 84x84 images,
# and the ratio node / raw for the same render setting: ROUNDS rounds on walker_walk, then one
# round on each of TASKS (the DMC-100k six by default), each at its benchmark action repeat.
#   usage: scripts/bench_sim.sh            (uses build_dev; BUILD_DIR=... to change)
#   env:   RAW_STEPS (20000) RAW_RENDER_STEPS (500) NODE_STEPS (5000) NODE_RENDER_STEPS (500)
#          ROUNDS (3) TASKS ("finger_spin cartpole_swingup reacher_easy cheetah_run
#          walker_walk ball_in_cup_catch"; empty: walker_walk rounds only) TASK_STEPS (5000)
#          TASK_RENDER_STEPS (200)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# shellcheck disable=SC1091
. scripts/env.sh
BUILD_DIR="${BUILD_DIR:-build_dev}"
RAW_STEPS="${RAW_STEPS:-20000}"
RAW_RENDER_STEPS="${RAW_RENDER_STEPS:-500}"
NODE_STEPS="${NODE_STEPS:-5000}"
NODE_RENDER_STEPS="${NODE_RENDER_STEPS:-500}"
ROUNDS="${ROUNDS:-3}"
TASKS="${TASKS-finger_spin cartpole_swingup reacher_easy cheetah_run walker_walk ball_in_cup_catch}"
TASK_STEPS="${TASK_STEPS:-5000}"
TASK_RENDER_STEPS="${TASK_RENDER_STEPS:-200}"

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

# A private master port: other people's roscore on 11311 must not see (or disturb) this.
port=$((12000 + RANDOM % 2000))
export ROS_MASTER_URI="http://localhost:$port"
node_rate() {  # $1 = render true|false, $2 = steps, $3 = task; prints agent-steps/s
  nice -n 10 roslaunch -p "$port" "$PWD/launch/sim_benchmark.launch" render:="$1" steps:="$2" \
    task:="${3:-walker_walk}" 2>&1 |
    awk '/^node lock-step:/ {sub(/.*= /, ""); print $1; found = 1} END {exit !found}'
}
raw_field() { awk -v k="$1" '$1 == k {print $2}' <<<"$2"; }

# Raw and node runs alternate, ROUNDS times, so that the load of the (shared) machine hits both
# alike; the medians are reported.
echo "load before: $(cut -d' ' -f1-3 /proc/loadavg)  cores: $(nproc)"
printf "%-6s %12s %12s %12s %12s %12s\n" round raw_state node_state raw_render84 node_render84 \
  render_fps
results=()
for round in $(seq 1 "$ROUNDS"); do
  raw="$(nice -n 10 "$BUILD_DIR/devel/lib/prospec/prospec_sim_benchmark" "$RAW_STEPS" \
    "$RAW_RENDER_STEPS")"
  rs="$(raw_field raw_state_only_agent_steps_per_s "$raw")"
  rr="$(raw_field raw_render84_agent_steps_per_s "$raw")"
  fps="$(raw_field raw_render84_frames_per_s "$raw")"
  ns="$(node_rate false "$NODE_STEPS")"
  nr="$(node_rate true "$NODE_RENDER_STEPS")"
  printf "%-6s %12s %12s %12s %12s %12s\n" "$round" "$rs" "$ns" "$rr" "$nr" "$fps"
  results+=("$rs $ns $rr $nr $fps")
done
printf "%s\n" "${results[@]}" | awk '
  function median(col,   i, n, v, t, j) {
    n = 0; for (i = 1; i <= NR; i++) v[++n] = row[i, col]
    for (i = 1; i <= n; i++) for (j = i + 1; j <= n; j++) if (v[j] < v[i]) { t = v[i]; v[i] = v[j]; v[j] = t }
    return n % 2 ? v[(n + 1) / 2] : (v[n / 2] + v[n / 2 + 1]) / 2
  }
  { for (c = 1; c <= 5; c++) row[NR, c] = $c }
  END {
    rs = median(1); ns = median(2); rr = median(3); nr = median(4); fps = median(5)
    printf "median raw walker_walk agent-steps/s: state only %.1f, 84x84 rgb %.1f; render+readback %.1f frames/s\n", rs, rr, fps
    printf "median node lock-step agent-steps/s:  state only %.1f, 84x84 rgb %.1f\n", ns, nr
    printf "ratio node/raw: state only %.1f%%, 84x84 rgb %.1f%%\n", 100 * ns / rs, 100 * nr / rr
  }'

# Each task once, at its benchmark action repeat (raw: prospec_sim_benchmark's keys for it).
if [ -n "$TASKS" ]; then
  printf "\n%-18s %7s %8s %12s %12s %12s %12s %12s\n" task repeat physics raw_state \
    node_state raw_render84 node_render84 render_fps
  for task in $TASKS; do
    raw="$(nice -n 10 "$BUILD_DIR/devel/lib/prospec/prospec_sim_benchmark" "$TASK_STEPS" \
      "$TASK_RENDER_STEPS" "$task")"
    header="$(head -n 1 <<<"$raw")"  # raw <task> (action repeat R, P physics steps ...)
    repeat="$(sed -E 's/.*action repeat ([0-9]+).*/\1/' <<<"$header")"
    physics="$(sed -E 's/.*, ([0-9]+) physics steps.*/\1/' <<<"$header")"
    printf "%-18s %7s %8s %12s %12s %12s %12s %12s\n" "$task" "$repeat" "$physics" \
      "$(raw_field raw_state_only_agent_steps_per_s "$raw")" \
      "$(node_rate false "$TASK_STEPS" "$task")" \
      "$(raw_field raw_render84_agent_steps_per_s "$raw")" \
      "$(node_rate true "$TASK_RENDER_STEPS" "$task")" \
      "$(raw_field raw_render84_frames_per_s "$raw")"
  done
fi
echo "load after: $(cut -d' ' -f1-3 /proc/loadavg)"
