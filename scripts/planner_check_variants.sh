#!/usr/bin/env bash
# The planner's pick on one state checkpoint under several planner settings (issue 26,
# docs/studies/planner_value.md "Issue 26: what the planner's pick is worth, by planner setting"): as the run
# plans (k, t of the run), the critic alone (t = 0), wider candidates (temperature 2), more
# candidates (k = 8) and both. Each writes runs/planner_check/<name>_<variant>/.
#   usage: scripts/planner_check_variants.sh CHECKPOINT NAME [extra prospec_planner_check args]
#   env:   BUILD_DIR (build/prospec)
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
# shellcheck disable=SC1091
. scripts/env.sh
[ $# -ge 2 ] || { echo "usage: $0 CHECKPOINT NAME [args]" >&2; exit 2; }
checkpoint="$1" name="$2"
shift 2
bin="$(find "${BUILD_DIR:-build/prospec}" -name prospec_planner_check -type f -perm -u+x | head -n 1)"
[ -n "$bin" ] || { echo "planner_check_variants.sh: build prospec_planner_check first" >&2; exit 1; }
variants=("t6" "t0 --horizon 0" "T2 --set prospec.planner_candidate_temperature=2"
          "T2k8 --k 8 --set prospec.planner_candidate_temperature=2" "k8 --k 8")
for v in "${variants[@]}"; do
  variant="${v%% *}"
  # shellcheck disable=SC2206
  args=(${v#"$variant"})
  echo "== $variant ${args[*]:-} $(date -u +%T)"
  nice -n 10 "$bin" --checkpoint "$checkpoint" --episodes 2 --every 1 "${args[@]}" "$@" \
    --out "runs/planner_check/${name}_${variant}" | tail -n 4
done
