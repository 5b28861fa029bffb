#!/usr/bin/env bash
# Several simulators feeding one agent (docs/studies/ros_loop.md, "Several simulators"): train.launch
# sims:=N for N in 1 2 4, walker_walk, Table 14 networks and planner (k = 3, t = 6), lock-step,
# reproducible rounds (one batched acting pass per round of N observations):
#   - collection alone (sac.updates_per_step=0: the agent acts, stores, does not learn), state
#     and pixels (100x100 frames, as train.launch renders them);
#   - with learning (state, the CPU profile, 1 update per agent step of any stream).
# Each run: BENCH_WARMUP s, then the agent's training_stats.csv rows (one per second) over
# BENCH_DURATION s give agent steps/s and updates/s (medians of the per-second rates); env
# steps/s = agent steps/s x action repeat (2). The ceiling, measured in the same run: N x the
# raw in-process simulator loop (prospec_sim_benchmark, random actions, no ROS, no agent), the
# rate N simulators would reach with a core each (this machine has nproc of them).
#   scripts/bench_streams.sh [N...]          (default: 1 2 4)
#   env: PROSPEC_BUILD (default build/prospec), BENCH_WARMUP (15), BENCH_DURATION (30),
#        BENCH_PREFIX (default "nice -n 5"), BENCH_OBS ("state pixels"), BENCH_LEARNING (1)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/env.sh"
build="${PROSPEC_BUILD:-$PROSPEC_ROOT/build/prospec}"
set +u; . "$build/devel/setup.sh"; set -u
export ROS_PACKAGE_PATH="$PROSPEC_ROOT:${ROS_PACKAGE_PATH:-}"
port=$((13000 + RANDOM % 2000))
export ROS_MASTER_URI="http://localhost:$port"
warmup="${BENCH_WARMUP:-15}" duration="${BENCH_DURATION:-30}"
read -r -a prefix <<< "${BENCH_PREFIX:-nice -n 5}"
read -r -a observations <<< "${BENCH_OBS:-state pixels}"
ns=("$@")
[ ${#ns[@]} -gt 0 ] || ns=(1 2 4)
out=/tmp/prospec_bench_streams
mkdir -p "$out"

raw="$("$build/devel/lib/prospec/prospec_sim_benchmark" 20000 500 walker_walk --image-size 100)"
raw_state=$(awk '$1 == "raw_state_only_agent_steps_per_s" {print $2}' <<<"$raw")
raw_pixels=$(awk '$1 == "raw_render100_agent_steps_per_s" {print $2}' <<<"$raw")
echo "cores: $(nproc)  load before: $(cut -d' ' -f1-3 /proc/loadavg)"
echo "raw simulator loop (one process): state $raw_state, pixels 100x100 $raw_pixels agent steps/s"

# $1 label, $2 N, $3 obs, $4 overrides, $5 profile: prints "agent_steps/s updates/s"
measure() {
  local dir="$out/$1"
  rm -rf "$dir"
  "${prefix[@]}" roslaunch -p "$port" "$PROSPEC_ROOT/launch/train.launch" task:=walker_walk \
    obs:="$3" sims:="$2" seed:=1 run_dir:="$dir" profile:="$5" overrides:="$4" \
    robot_state_publisher:=false > "$dir.log" 2>&1 &
  local pid=$!
  sleep $((warmup + duration + 3))
  kill -INT "$pid" 2>/dev/null || true
  wait "$pid" 2>/dev/null || true
  # training_stats.csv columns: agent_steps 3, updates 4, updates_per_second 17,
  # agent_steps_per_second 18; rows after the warm-up, the last partial second dropped.
  python3 - "$dir/training_stats.csv" "$warmup" "$duration" <<'PY'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
skip, keep = int(sys.argv[2]), int(sys.argv[3])
window = rows[skip:skip + keep]
if len(window) < keep // 2:
    print("nan nan")
else:
    print("%.1f %.1f" % (statistics.median(float(r["agent_steps_per_second"]) for r in window),
                         statistics.median(float(r["updates_per_second"]) for r in window)))
PY
}

collect="[sac.updates_per_step=0, train.eval_every_env_steps=1000000000, train.total_env_steps=1000000000]"
learn="[train.eval_every_env_steps=1000000000, train.total_env_steps=1000000000]"
printf "%-28s %3s %14s %14s %11s %16s %7s\n" run N agent_steps/s env_steps/s updates/s \
  "N x raw (ceiling)" fraction
for obs in "${observations[@]}"; do
  ceiling=$([ "$obs" = pixels ] && echo "$raw_pixels" || echo "$raw_state")
  for n in "${ns[@]}"; do
    read -r steps updates < <(measure "collect_${obs}_n$n" "$n" "$obs" "$collect" "")
    ideal=$(python3 -c "print('%.1f' % ($n * $ceiling))")
    printf "%-28s %3s %14s %14s %11s %16s %7s\n" "collect $obs" "$n" "$steps" \
      "$(python3 -c "print('%.1f' % (2 * float('$steps')))")" "$updates" "$ideal" \
      "$(python3 -c "print('%.3f' % (float('$steps') / $ideal))")"
  done
done
if [ "${BENCH_LEARNING:-1}" = 1 ]; then
  for n in "${ns[@]}"; do
    read -r steps updates < <(measure "learn_state_n$n" "$n" state "$learn" \
      "$PROSPEC_ROOT/config/profiles/cpu_state.yaml")
    printf "%-28s %3s %14s %14s %11s %16s %7s\n" "learn state (CPU profile)" "$n" "$steps" \
      "$(python3 -c "print('%.1f' % (2 * float('$steps')))")" "$updates" "-" \
      "$(python3 -c "print('%.2f upd/step' % (float('$updates') / max(float('$steps'), 1e-9)))")"
  done
fi
