#!/usr/bin/env bash
# Real-time mode benchmark (docs/studies/ros_loop.md, "Real-time mode"): the simulator free-running
# at real_time_factor RTF (it steps on its own clock and holds the latest action between
# answers), the agent in async mode acting on the newest observation while its learner trains
# beside it; Table 14 networks and planner (k = 3, t = 6), walker_walk from state, batch 128.
# prospec_agent_latency measures obs -> action latency (p50, p99) and the control periods
# missed (an answer later than one period, or none), with training (sac.updates_per_step=1) and
# acting only (sac.updates_per_step=0), for each RTF.
#   scripts/bench_realtime.sh [RTF...]                  (default: 1 2)
#   env: PROSPEC_BUILD (default build/prospec), BENCH_WARMUP (20 s), BENCH_DURATION (40 s),
#        BENCH_PREFIX (e.g. "chrt -r 10": the pair at SCHED_RR; default "nice -n 5")
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/env.sh"
build="${PROSPEC_BUILD:-$PROSPEC_ROOT/build/prospec}"
set +u; . "$build/devel/setup.sh"; set -u
out=/tmp/prospec_bench_realtime
export ROS_MASTER_URI=http://localhost:11512
warmup="${BENCH_WARMUP:-20}" duration="${BENCH_DURATION:-40}"
read -r -a prefix <<< "${BENCH_PREFIX:-nice -n 5}"
config="$PROSPEC_ROOT/config/walker_walk.yaml"
common="env.observation=state,sac.batch_size=128,sac.initial_random_env_steps=100"
rtfs=("$@")
[ ${#rtfs[@]} -gt 0 ] || rtfs=(1 2)
mkdir -p "$out"
for rtf in "${rtfs[@]}"; do
  for learning in 1 0; do
    label="rtf${rtf}_updates_per_step${learning}"
    rm -rf "${out:?}/$label"
    result=$("${prefix[@]}" roslaunch -p 11512 "$PROSPEC_ROOT/bench/agent_benchmark.launch" \
      config:="$config" overrides:="[$common,sac.updates_per_step=$learning]" mode:=async \
      lock_step:=false real_time_factor:="$rtf" run_dir:="$out/$label" warmup:="$warmup" \
      duration:="$duration" probe:=false 2>&1 | grep "agent_latency:" || true)
    echo "[real_time_factor $rtf, $([ "$learning" = 1 ] && echo training || echo 'acting only')," \
      "load $(cut -d' ' -f1 /proc/loadavg)] ${result#agent_latency: }"
  done
done
