#!/usr/bin/env bash
# prospec_train from pixels past the initial random steps, planner on: the training loop's
# planner diagnostics compare the imagined next latent with the encoder's latent of the next
# frame stack (a pixel run once stopped here, at its first planned step, encoding the state
# vector as pixels), and the run writes train.csv, eval.csv and eval.png.
#   train_pixels_test.sh <prospec_train> <source dir>
set -euo pipefail
train="$1"
src="$2"
out="$(mktemp -d /tmp/prospec_train_pixels.XXXXXX)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; echo "--- log:"; cat "$out/log" 2>/dev/null || true; exit 1; }

# cartpole_swingup (action repeat 8): one 1000-env-step episode, its first 400 env steps random.
"$train" --config "$src/config/cartpole_swingup.yaml" --profile "$src/test/tools/tiny_profile.yaml" \
  --obs pixels --seed 2 --out "$out/run" --set train.total_env_steps=1000 \
  --set train.eval_every_env_steps=1000 >"$out/log" 2>&1 || fail "prospec_train exited $?"
python3 - "$out/run" <<'PY' || fail "the run's CSV files"
import csv, math, os, sys
run = sys.argv[1]
episodes = list(csv.DictReader(open(os.path.join(run, "train.csv"))))
assert len(episodes) == 1, f"{len(episodes)} episodes in train.csv"
mse = float(episodes[0]["planner_latent_mse"])
assert math.isfinite(mse) and mse > 0, f"planner_latent_mse {mse}"
evals = list(csv.DictReader(open(os.path.join(run, "eval.csv"))))
assert [int(e["env_steps"]) for e in evals] == [0, 1000], [e["env_steps"] for e in evals]
print(f"planner_latent_mse {mse:.4f}, evaluations at 0 and 1000 env steps")
PY
if command -v gnuplot >/dev/null; then
  [ -s "$out/run/eval.png" ] || fail "no eval.png although gnuplot is installed"
fi
echo "PASS"
