#!/usr/bin/env bash
# prospec_planner_check on a small trained cartpole checkpoint (tiny profile, state):
#  - its self-checks: the restored probe's observation is the episode's, and the imagined CQ it
#    recomputes with the learner's critic is the planner's own;
#  - t = 0: a candidate's imagined and real CQ, its critic Q and its real return are all
#    minQ(z_0, a_0) of the same observation, so every row has them equal and the real CQ's best
#    is always the planner's pick;
#  - k = 1: no choice, so nothing gained, the pick is the best value and explores as the
#    candidates do; as in evaluation, candidate 0 is the policy mean (distance 0);
#  - the value rollouts sample the policy (4 of them do not agree to the last digit);
#  - the imagined latents' error per horizon step, and that of "nothing changes", for t = 2;
#  - the position probe: fitted on its own episode's every step, then the imagined and the real
#    latents' decoded positions' errors per horizon step (absent with --probe-episodes 0);
#  - bad input (no such checkpoint, a run without planner, pixels asked for, several rollouts of
#    the policy mean): one line, exit 1.
#   planner_check_test.sh <prospec_train> <prospec_planner_check> <source dir>
set -euo pipefail
train="$1"
check="$2"
src="$3"
out="$(mktemp -d /tmp/prospec_planner_check.XXXXXX)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; for f in "$out"/*.log; do echo "--- $f:"; tail -20 "$f"; done; exit 1; }
export OMP_NUM_THREADS=1

# cartpole_swingup (action repeat 8): 3 episodes, learning after the first 400 env steps.
"$train" --config "$src/config/cartpole_swingup.yaml" --profile "$src/test/tools/tiny_profile.yaml" \
  --seed 4 --out "$out/run" --set train.total_env_steps=3000 --set train.eval_episodes=0 \
  >"$out/train.log" 2>&1 || fail "prospec_train exited $?"
ckpt="$out/run/checkpoint"

field() {  # field <summary.csv> <name>
  python3 -c 'import csv,sys; r=next(csv.DictReader(open(sys.argv[1]))); print(r[sys.argv[2]])' "$1" "$2"
}
"$check" --checkpoint "$ckpt" --episodes 1 --every 5 --value-steps 20 --probe-episodes 1 \
  --probe-steps 500 --out "$out/default" >"$out/default.log" 2>&1 || fail "default check exited $?"
# The position probe: fitted on every step of its one episode (125 agent steps and the first
# observation), before the scored episode.
grep -q "probe: fitted on 126 real latents of 1 episode" "$out/default.log" ||
  fail "the probe's episode: $(grep probe: "$out/default.log")"
python3 - "$out/default" <<'PY' || fail "default check's files"
import csv, math, os, sys
d = sys.argv[1]
s = next(csv.DictReader(open(os.path.join(d, "planner_check_summary.csv"))))
rows = list(csv.DictReader(open(os.path.join(d, "planner_check.csv"))))
steps = int(float(s["steps"]))
assert steps == 25, f"125 agent steps, every 5th scored: {steps}"  # planner_enabled by default
assert len(rows) == 3 * steps, f"{len(rows)} rows for {steps} steps of k = 3"
assert float(s["restore_error"]) < 1e-6, f"restore_error {s['restore_error']}"
assert float(s["planner_cq_error"]) < 1e-3, f"planner_cq_error {s['planner_cq_error']}"
for r in rows:
    assert all(math.isfinite(float(r[k]))
               for k in ("imagined_cq", "real_cq", "value", "critic_q", "real_return")), r
    assert float(r["mean_distance"]) > 0, f"a sampled first action is the policy mean: {r}"
# t = 2: the real return sums the simulator's rewards for a_0, a_1 and bootstraps at z_2, so it
# is not the real CQ (a sum of three Q-values), nor the critic alone's minQ(z_0, a_0), which is
# the first term of the imagined CQ.
assert any(abs(float(r["real_return"]) - float(r["real_cq"])) > 1e-3 for r in rows)
assert all(float(r["critic_q"]) != float(r["imagined_cq"]) for r in rows)
assert sum(int(r["chosen"]) for r in rows) == steps, "one pick per step"
for k in ("agree_real", "agree_value", "gain", "gain_oracle", "gain_critic", "gain_real_return"):
    assert math.isfinite(float(s[k])), f"{k} {s[k]}"
for k in ("gain", "gain_critic", "gain_real_return", "gain_real"):
    assert float(s["gain_oracle"]) >= float(s[k]) - 1e-9, f"{k}: no pick beats the best"
assert float(s["value_noise"]) > 0, f"4 sampled rollouts agree exactly: {s['value_noise']}"
# The imagination's error per horizon step (the tiny profile's t = 2), and that of "nothing
# changes" beside it.
for h in range(1, 3):
    for k in (f"latent_mse_h{h}", f"still_mse_h{h}"):
        assert math.isfinite(float(s[k])) and float(s[k]) > 0, f"{k} {s.get(k)}"
assert "latent_mse_h3" not in s, "a horizon step past t"
# The imagined and the real latents' decoded positions against the real ones, per horizon step.
for h in range(1, 3):
    for k in (f"position_error_h{h}", f"probe_position_error_h{h}"):
        assert math.isfinite(float(s[k])) and float(s[k]) >= 0, f"{k} {s.get(k)}"
assert math.isfinite(float(s["probe_mse"])), s.get("probe_mse")
assert "position_error_h3" not in s, "a position past t"
print(f"{steps} steps: agree_real {float(s['agree_real']):.2f}, gain {float(s['gain']):.3f}")
PY

# scripts/planner_check_table.py --positions reads them back: one row for the check, none for a
# check without the probe (exit 1, named on stderr).
table="$(python3 "$src/scripts/planner_check_table.py" --positions "$out" default)" ||
  fail "the position table: exit $?"
echo "$table" | grep -q "^| default | 25 | " || fail "the position table: $table"

# The pickers' table of a check still being written (its per-candidate rows cut inside a row,
# no summary yet) leaves the partial step out instead of failing.
mkdir "$out/cut_k8"
{ sed '$d' "$out/default/planner_check.csv"; tail -n 1 "$out/default/planner_check.csv" |
  cut -d, -f1-3 | tr -d '\n'; } >"$out/cut_k8/planner_check.csv"
table="$(python3 "$src/scripts/planner_check_table.py" "$out" cut)" ||
  fail "the table of a check being written: exit $?"
echo "$table" | grep -q "^| cut, k=8 | " || fail "the table of a check being written: $table"

"$check" --checkpoint "$ckpt" --episodes 1 --every 5 --value-steps 5 --horizon 0 \
  --probe-episodes 0 --out "$out/t0" >"$out/t0.log" 2>&1 || fail "t = 0 check exited $?"
python3 - "$out/t0" <<'PY' || fail "t = 0: imagined and real CQ differ"
import csv, os, sys
d = sys.argv[1]
for r in csv.DictReader(open(os.path.join(d, "planner_check.csv"))):
    # At t = 0 every score is minQ(z_0, a_0): imagined and real CQ, the critic alone, and the
    # real return (no reward yet, bootstrapped at once).
    a = float(r["imagined_cq"])
    for k in ("real_cq", "critic_q", "real_return"):
        assert abs(a - float(r[k])) <= 1e-5 * max(1.0, abs(a)), (k, r)
PY
[ "$(field "$out/t0/planner_check_summary.csv" agree_real)" = 1 ] || fail "t = 0: agree_real not 1"
head -1 "$out/t0/planner_check_summary.csv" | grep -qv latent_mse_h || fail "t = 0: a horizon step"

"$check" --checkpoint "$ckpt" --episodes 1 --every 25 --value-steps 5 --k 1 --probe-episodes 0 \
  --out "$out/k1" >"$out/k1.log" 2>&1 || fail "k = 1 check exited $?"
[ "$(field "$out/k1/planner_check_summary.csv" gain)" = 0 ] || fail "k = 1: gain not 0"
[ "$(field "$out/k1/planner_check_summary.csv" agree_value)" = 1 ] || fail "k = 1: not the best"
[ "$(field "$out/k1/planner_check_summary.csv" pick_distance)" = 1 ] || fail "k = 1: pick_distance"
if head -1 "$out/k1/planner_check_summary.csv" | grep -q position_error; then
  fail "--probe-episodes 0: position fields"
fi
if python3 "$src/scripts/planner_check_table.py" --positions "$out" k1 >/dev/null 2>&1; then
  fail "the position table of a check without the probe: exit 0"
fi

# As in evaluation, candidate 0 is the policy mean: its distance from the mean is 0, the
# sampled ones' is not.
"$check" --checkpoint "$ckpt" --episodes 1 --every 25 --value-steps 5 --deterministic \
  --probe-episodes 0 --out "$out/eval" >"$out/eval.log" 2>&1 || fail "evaluation check exited $?"
python3 - "$out/eval" <<'PY' || fail "evaluation: candidate 0's distance from the mean"
import csv, os, sys
for r in csv.DictReader(open(os.path.join(sys.argv[1], "planner_check.csv"))):
    d = float(r["mean_distance"])
    assert (d < 1e-5) if r["candidate"] == "0" else (d > 1e-3), r
PY

one_line_error() {  # one_line_error <what> <pattern> <args...>
  local what="$1" pattern="$2"
  shift 2
  if "$check" "$@" >"$out/bad.log" 2>&1; then fail "$what: exit 0"; fi
  [ "$(wc -l <"$out/bad.log")" -eq 1 ] || fail "$what: not one line: $(cat "$out/bad.log")"
  grep -q "$pattern" "$out/bad.log" || fail "$what: $(cat "$out/bad.log")"
}
one_line_error "missing checkpoint" "prospec_planner_check:" --checkpoint "$out/none"
one_line_error "no planner" "no planner" --checkpoint "$ckpt" --set prospec.planner_enabled=false
one_line_error "pixels" "state runs only" --checkpoint "$ckpt" --set env.observation=pixels
one_line_error "probe episodes" "probe-episodes" --checkpoint "$ckpt" --probe-episodes -1
one_line_error "mean rollouts" "all the same" --checkpoint "$ckpt" --value-policy mean \
  --value-rollouts 2
echo "PASS"
