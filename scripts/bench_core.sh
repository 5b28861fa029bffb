#!/usr/bin/env bash
# Learning-core benchmarks (docs/studies/learning_core.md, "Learning core"):
#   scripts/bench_core.sh bench            GEMM rate, encoder scaling, update times, replay memory
#   scripts/bench_core.sh learn [STEPS] [SEEDS...]
#                                          state-based walker-walk SAC runs (default 20000 env
#                                          steps, seed 1), eval curve PNG via gnuplot if present
# BUILD_DIR selects the build directory (default build_dev). Runs under nice: the machines are
# shared.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
. "$ROOT/scripts/env.sh"
BUILD_DIR="${BUILD_DIR:-$ROOT/build_dev}"
find_bin() {
  local found
  found="$(find "$BUILD_DIR" -name "$1" -type f -perm -u+x 2>/dev/null | head -1)"
  [ -n "$found" ] || { echo "bench_core: $1 not built in $BUILD_DIR" >&2; exit 1; }
  echo "$found"
}
mode="${1:-bench}"
case "$mode" in
  bench)
    shift || true
    nice -n 10 "$(find_bin prospec_core_benchmark)" "$@"
    ;;
  learn)
    steps="${2:-20000}"
    shift 2 || shift || true
    seeds=("$@")
    [ ${#seeds[@]} -gt 0 ] || seeds=(1)
    train="$(find_bin prospec_train)"
    for seed in "${seeds[@]}"; do
      out="$ROOT/runs/walker_walk_state_s$seed"
      rm -rf "$out"  # each call is a new run (prospec_train refuses a fresh one over a checkpoint)
      nice -n 10 "$train" --config "$ROOT/config/walker_walk.yaml" --obs state --seed "$seed" \
        --out "$out" --set train.total_env_steps="$steps" --set train.eval_every_env_steps=2000 \
        --set prospec.planner_enabled=false --set prospec.prediction_loss=false \
        --set prospec.cycle_loss=false
    done
    if command -v gnuplot >/dev/null; then
      plot="plot"
      for seed in "${seeds[@]}"; do
        plot="$plot '$ROOT/runs/walker_walk_state_s$seed/eval.csv' every ::1 using 1:2 with linespoints title 'seed $seed',"
      done
      gnuplot -e "set datafile separator ','; set terminal pngcairo size 800,500 noenhanced; \
        set output '$ROOT/docs/core_walker_walk_state.png'; set xlabel 'env steps'; \
        set ylabel 'eval return (10 episodes, deterministic)'; set key left top; \
        set title 'SAC from state, walker-walk (prospec_train)'; ${plot%,}"
      echo "curve: docs/core_walker_walk_state.png"
    fi
    ;;
  *)
    echo "usage: $0 bench [benchmark args] | learn [env_steps] [seeds...]" >&2
    exit 2
    ;;
esac
