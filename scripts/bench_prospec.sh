#!/usr/bin/env bash
# ProSpec components benchmark (docs/studies/acting_and_planner.md, "ProSpec components"): one action at batch 1
# with the planner (k=3 t=6, k=9 t=3) vs the plain policy, pixels and state; plan() and its
# parts; one Learner::update() at batch 512 without / with the ProSpec losses and where the
# extra time goes. Single thread, niced (the machine is shared).
#   usage: scripts/bench_prospec.sh [--quick] [--no-pixel-updates] [--threads N] [--cpu-time]
#          [--acting-only]
#   env:   BUILD_DIR (build_dev)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# shellcheck disable=SC1091
. scripts/env.sh
BUILD_DIR="${BUILD_DIR:-build_dev}"
bin="$(find "$BUILD_DIR" -name prospec_benchmark -type f -perm -u+x | head -n 1)"
if [ -z "$bin" ]; then
  echo "bench_prospec.sh: no prospec_benchmark under $BUILD_DIR: build the target first" >&2
  exit 1
fi
echo "== $(date -u +%FT%TZ) $(uname -m), $(nproc) cores, load: $(cut -d' ' -f1-3 /proc/loadavg)"
nice -n 10 "$bin" "$@"
echo "== load after: $(cut -d' ' -f1-3 /proc/loadavg)"
