#!/usr/bin/env bash
# Two prospec_train builds on the same short pixel run, back to back (docs/studies/pixel_updates.md, "The
# trainer's own profile"): wall time and agent steps/s of each, and whether every learning
# column of train.csv and eval.csv came out identical (a speed change must not change a seed's run).
#   usage: scripts/bench_trainer_pair.sh BEFORE_DIR AFTER_DIR [ENV_STEPS] [-- --set key=value ...]
#          each DIR holds prospec_train (and the libprospec_sim.so it was built with)
#   env:   PAIR_OUT=DIR keeps both runs' train.csv / eval.csv there (default: a temporary folder)
#   default: cartpole_swingup from pixels, the CPU pixel profile, ProSpec-NP, seed 5, 3000 env
#   steps (1000 of them random, so ~250 updates)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# shellcheck disable=SC1091
. scripts/env.sh
[ $# -ge 2 ] || { sed -n 2,10p "$0"; exit 2; }
before="$1" after="$2"
shift 2
steps=3000
if [ $# -gt 0 ] && [ "$1" != "--" ]; then steps="$1"; shift; fi
[ $# -gt 0 ] && [ "$1" = "--" ] && shift
for dir in "$before" "$after"; do
  [ -x "$dir/prospec_train" ] || { echo "bench_trainer_pair: no $dir/prospec_train" >&2; exit 1; }
done
if [ -n "${PAIR_OUT:-}" ]; then
  out="$PAIR_OUT"
  mkdir -p "$out"
else
  out="$(mktemp -d)"
  trap 'rm -rf "$out"' EXIT
fi
echo "== $(date -u +%FT%TZ) $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg)"
for side in before after; do
  dir="$before"
  [ "$side" = after ] && dir="$after"
  rm -rf "${out:?}/$side"  # each pair is two fresh runs (prospec_train refuses one over a checkpoint)
  start=$(date +%s.%N)
  LD_LIBRARY_PATH="$dir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" nice -n 5 "$dir/prospec_train" \
    --config config/cartpole_swingup.yaml --obs pixels --seed 5 \
    --profile config/profiles/cpu_pixels.yaml --out "$out/$side" \
    --set system.learner_threads=1 --set system.acting_threads=1 \
    --set prospec.planner_enabled=false --set train.eval_every_env_steps=100000 \
    --set train.total_env_steps="$steps" "$@" >"$out/$side.log" 2>&1 ||
    { echo "bench_trainer_pair: $side failed:" >&2; tail -3 "$out/$side.log" >&2; exit 1; }
  wall=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.1f", b - a }')
  # agent_steps_per_s of the episodes after the random ones; the rows without the timing columns
  awk -F, -v rows="$out/$side.rows" '
    NR == 1 { for (i = 1; i <= NF; ++i) { timing[i] = $i == "agent_steps_per_s" || $i == "wall_s"
                                          if ($i == "agent_steps_per_s") rate = i } }
    NR > 2 { printf "%s ", $rate }
    { line = ""; for (i = 1; i <= NF; ++i) if (!timing[i]) line = line $i ","; print line > rows }
  ' "$out/$side/train.csv" >"$out/$side.rate"
  echo "$side ($dir): wall $wall s, agent steps/s per episode after the first: $(cat "$out/$side.rate")"
done
if cmp -s "$out/before.rows" "$out/after.rows" && cmp -s "$out/before/eval.csv" "$out/after/eval.csv"
then
  echo "learning: identical (train.csv's learning columns and eval.csv)"
else
  echo "learning: DIFFERENT"
  diff "$out/before.rows" "$out/after.rows" | head -5
fi
echo "== load after: $(cut -d' ' -f1-3 /proc/loadavg)"
