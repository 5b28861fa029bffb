#!/usr/bin/env bash
# ProSpec against ProSpec-NP (planner off) from state, on a budget that fits a 2-core machine:
#   scripts/compare_prospec.sh [TASK] [ENV_STEPS] [SEEDS...]
# Small-network settings of the core's learning test (hidden 256, batch 128, lr 1e-3; not
# Table 14). Final evaluation returns go to runs/compare_<task>/summary.csv.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# shellcheck disable=SC1091
. "$ROOT/scripts/env.sh"
BUILD_DIR="${BUILD_DIR:-$ROOT/build_dev}"
task="${1:-cartpole_swingup}"
steps="${2:-32000}"
shift 2 || shift || true
seeds=("$@")
[ ${#seeds[@]} -gt 0 ] || seeds=(1 2 3)
train="$(find "$BUILD_DIR" "$ROOT/install" -name prospec_train -type f -perm -u+x 2>/dev/null | head -1 || true)"
[ -n "$train" ] || { echo "compare_prospec: prospec_train not built" >&2; exit 1; }
small=(--set network.hidden_dim=256 --set network.state_hidden_dim=256 --set sac.batch_size=128
  --set sac.actor_lr=1e-3 --set sac.critic_lr=1e-3 --set sac.encoder_lr=1e-3
  --set sac.alpha_lr=1e-3 --set aux.lr=1e-3 --set sac.initial_random_env_steps=4000
  --set train.eval_every_env_steps=8000 --set train.eval_episodes=5
  --set train.total_env_steps="$steps")
out="$ROOT/runs/compare_$task"
mkdir -p "$out"
echo "variant,seed,final_eval_return,wall_s" > "$out/summary.csv"
for seed in "${seeds[@]}"; do
  for variant in prospec prospec_np; do
    extra=()
    [ "$variant" = prospec_np ] && extra=(--set prospec.planner_enabled=false)
    start=$(date +%s)
    nice -n 10 "$train" --config "$ROOT/config/$task.yaml" --obs state --seed "$seed" \
      --out "$out/${variant}_s$seed" "${small[@]}" "${extra[@]}" > "$out/${variant}_s$seed.log" 2>&1
    wall=$(( $(date +%s) - start ))
    final=$(tail -1 "$out/${variant}_s$seed/eval.csv" | cut -d, -f2)
    echo "$variant,$seed,$final,$wall" | tee -a "$out/summary.csv"
  done
done
