#!/usr/bin/env bash
# Copies grids' summaries, finished or not, into docs/results: the per-run evaluation rows
# (summary.csv) and the table (results.md) behind docs/RESULTS.md's figures, and each task's
# curves, so that what a running grid has shown so far can be committed and checked; and each
# run's own CSVs and status (docs/results/<name>_runs/, `prospec_grid.py archive`), from which
# `prospec_grid.py restore` brings the finished runs back when runs/ is lost with a machine.
#   usage: scripts/snapshot_results.sh GRID_NAME...   (runs/grid_<name> -> docs/results/<name>*)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
[ $# -ge 1 ] || { echo "usage: $0 GRID_NAME..." >&2; exit 2; }
for name in "$@"; do
  dir="runs/grid_$name"
  [ -d "$dir" ] || { echo "snapshot_results.sh: no $dir" >&2; exit 1; }
  python3 scripts/prospec_grid.py summarize "$dir" > /dev/null
  cp "$dir/results.md" "docs/results/$name.md"
  cp "$dir/summary.csv" "docs/results/${name}_summary.csv"
  python3 scripts/prospec_grid.py archive "$dir" "docs/results/${name}_runs" > /dev/null
  for png in "$dir"/*.png; do
    [ -e "$png" ] && cp "$png" "docs/results/${name}_$(basename "$png")"
  done
  echo "$name: $(($(wc -l < "$dir/summary.csv") - 1)) evaluation rows -> docs/results/$name.md, ${name}_summary.csv"
done
