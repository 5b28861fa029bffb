#!/usr/bin/env bash
# The pixel step part by part (docs/RESULTS.md, "The pixel step, part by part"): for each
# prospec_train build given and each learner thread count, a fresh walker_walk run from pixels
# with the CPU pixel profile (ProSpec, k = 3, t = 6, batch 128) through its 1000 random env
# steps, then `--profile-steps` agent steps timed part by part (render, act, each encoder pass,
# the flow and heads, backward, optimiser steps); each table is printed and kept.
#   usage: scripts/bench_step_profile.sh OUT_DIR BUILD_DIR... [-- --set key=value ...]
#          each BUILD_DIR holds prospec_train (and the libprospec_sim.so it was built with);
#   env:   THREADS="1 2" (learner threads to measure), STEPS=60, TASK=walker_walk
# Builds alternate within each thread count, so that a drift of the machine's speed shows as
# a difference between rounds rather than between builds: run it on an idle machine.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# shellcheck disable=SC1091
. scripts/env.sh
[ $# -ge 2 ] || { sed -n 2,11p "$0"; exit 2; }
out="$1"
shift
builds=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do builds+=("$1"); shift; done
[ $# -gt 0 ] && shift
mkdir -p "$out"
for threads in ${THREADS:-1 2}; do
  for dir in "${builds[@]}"; do
    [ -x "$dir/prospec_train" ] || { echo "bench_step_profile: no $dir/prospec_train" >&2; exit 1; }
    name="$(basename "$dir")_t$threads"
    rm -rf "${out:?}/$name"
    echo "== $name: $(date -u +%FT%TZ), load $(cut -d' ' -f1-3 /proc/loadavg)"
    LD_LIBRARY_PATH="$dir${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}" "$dir/prospec_train" \
      --config "config/${TASK:-walker_walk}.yaml" --obs pixels --seed 1 \
      --profile config/profiles/cpu_pixels.yaml --out "$out/$name" \
      --profile-steps "${STEPS:-60}" --set train.eval_episodes=0 \
      --set system.learner_threads="$threads" --set system.acting_threads=1 "$@" \
      >"$out/$name.log" 2>&1 || { tail -3 "$out/$name.log" >&2; exit 1; }
    cp "$out/$name/step_profile.txt" "$out/$name.txt"
    rm -rf "${out:?}/$name"  # the run's checkpoint and replay: not needed
    cat "$out/$name.txt"
  done
done
