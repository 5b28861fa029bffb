#!/usr/bin/env bash
# prospec_train --resume continues the run it stopped, not a similar one: a run interrupted at
# an episode boundary and resumed from its checkpoint must give the same episodes (train.csv's
# returns, to the printed digits) as the same run without the interruption, learning included
# (by default, train.checkpoint_replay, the replay, networks, optimisers and every random stream
# are in the checkpoint). A checkpoint saved without its replay resumes with a warning that says
# so. The weights kept at each multiple of train.keep_checkpoint_every_env_steps are the run's at
# that step (resuming the one kept at 2000 gives the interrupted run's next episode); a resumed
# run's progress line shows its last evaluation kept. A fresh run is refused over a checkpoint
# and drops the rows of an attempt that left none. Tiny test config, walker_walk from state, one
# libtorch thread.
#   train_resume_test.sh <prospec_train> <source dir>
set -euo pipefail
train="$1"
src="$2"
out="$(mktemp -d /tmp/prospec_train_resume.XXXXXX)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; for f in "$out"/*.log; do echo "--- $f:"; tail -20 "$f"; done; exit 1; }
export OMP_NUM_THREADS=1

# 500 agent steps per episode (action repeat 2), learning from agent step 20 on.
common=(--config "$src/test/agent/small_state.yaml"
  --set train.eval_every_env_steps=1000000 --set train.eval_episodes=0
  --set train.log_every_episodes=1 --set train.checkpoint_every_env_steps=1000)
"$train" "${common[@]}" --out "$out/whole" --set train.total_env_steps=4000 \
  --set train.keep_checkpoint_every_env_steps=2000 >"$out/whole.log" 2>&1 ||
  fail "the uninterrupted run failed"
[ -f "$out/whole/checkpoints/2000/state.pt" ] && [ -f "$out/whole/checkpoints/4000/state.pt" ] ||
  fail "no weights kept at 2000 and 4000: $(ls "$out/whole/checkpoints" 2>&1)"
[ -e "$out/whole/checkpoints/2000/replay.pt" ] && fail "a kept checkpoint holds the replay"
"$train" "${common[@]}" --out "$out/parts" --set train.total_env_steps=2000 >"$out/first.log" 2>&1 ||
  fail "the first part failed"
"$train" --resume "$out/parts/checkpoint" --set train.total_env_steps=4000 >"$out/second.log" 2>&1 ||
  fail "the resumed part failed"
grep -q "^resumed from .* at 2000 env steps" "$out/second.log" || fail "did not resume at 2000"
grep -q "holds no replay" "$out/second.log" && fail "warned of a missing replay that was saved"

returns() { awk -F, 'NR > 1 { print $1, $2, $3 }' "$1/train.csv"; }
whole="$(returns "$out/whole")"
parts="$(returns "$out/parts")"
[ "$(echo "$whole" | wc -l)" -eq 4 ] || fail "expected 4 episodes, got: $whole"
echo "uninterrupted: $(echo "$whole" | tr '\n' '|')"
echo "resumed:       $(echo "$parts" | tr '\n' '|')"
[ "$whole" = "$parts" ] || fail "the resumed run's episodes differ from the uninterrupted run's"
"$train" "${common[@]}" --out "$out/noreplay" --set train.total_env_steps=1000 \
  --set train.checkpoint_replay=false >"$out/noreplay.log" 2>&1 || fail "the run without replay failed"
"$train" --resume "$out/noreplay/checkpoint" --set train.total_env_steps=1000 \
  >"$out/noreplay_resume.log" 2>&1 || fail "resuming the checkpoint without replay failed"
grep -q "holds no replay" "$out/noreplay_resume.log" ||
  fail "resuming a checkpoint without replay gave no warning"
# The weights kept at 2000 are the run's at 2000: resumed, both without a replay, the kept one
# and the final checkpoint of the same run stopped at 2000 without its replay train the same next
# episode.
"$train" --resume "$out/whole/checkpoints/2000" --out "$out/kept" --set train.total_env_steps=3000 \
  >"$out/kept.log" 2>&1 || fail "resuming the kept checkpoint failed"
grep -q "^resumed from .* at 2000 env steps" "$out/kept.log" || fail "the kept one is not at 2000"
grep -q "holds no replay" "$out/kept.log" || fail "the kept one's missing replay not said"
"$train" "${common[@]}" --out "$out/at2000" --set train.total_env_steps=2000 \
  --set train.checkpoint_replay=false >"$out/at2000.log" 2>&1 || fail "the run to 2000 failed"
"$train" --resume "$out/at2000/checkpoint" --out "$out/kept_ref" --set train.total_env_steps=3000 \
  >"$out/kept_ref.log" 2>&1 || fail "resuming the run to 2000 failed"
[ "$(returns "$out/kept" | tail -1)" = "$(returns "$out/kept_ref" | tail -1)" ] ||
  fail "the kept weights train differently: $(returns "$out/kept" | tail -1) vs $(returns "$out/kept_ref" | tail -1)"
# A resumed run's progress line goes on from its last evaluation kept (eval.csv's row at 2000),
# not from nan: stopped at 3000, its next evaluation is at 4000, after the first line.
"$train" "${common[@]}" --out "$out/evals" --set train.total_env_steps=3000 \
  --set train.eval_every_env_steps=2000 --set train.eval_episodes=1 >"$out/evals.log" 2>&1 ||
  fail "the run with evaluations failed"
"$train" --resume "$out/evals/checkpoint" --set train.total_env_steps=4000 \
  >"$out/evals_resume.log" 2>&1 || fail "resuming the run with evaluations failed"
at2000="$(awk -F, '$1 == 2000 { printf "%.1f", $2 }' "$out/evals/eval.csv")"
[ -n "$at2000" ] || fail "no evaluation at 2000: $(cat "$out/evals/eval.csv")"
first="$(grep -m1 'last eval' "$out/evals_resume.log")"
echo "$first" | grep -q "last eval $at2000 |" ||
  fail "the resumed run's first progress line does not show the evaluation at 2000 ($at2000): $first"
# A fresh run into a directory that holds a checkpoint is refused in one line and changes
# nothing there; one whose earlier attempt left rows but no checkpoint (killed before its first
# save) starts from 0 without them: its CSVs hold the same rows as a run in an empty directory.
files=("$out/evals/train.csv" "$out/evals/eval.csv" "$out/evals/checkpoint/state.pt")
before="$(md5sum "${files[@]}")"
if "$train" "${common[@]}" --out "$out/evals" --set train.total_env_steps=2000 >"$out/over.log" 2>&1; then
  fail "a fresh run over a checkpoint was not refused"
fi
[ "$(wc -l <"$out/over.log")" -eq 1 ] && grep -q "holds a run's checkpoint" "$out/over.log" ||
  fail "the refusal is not one line: $(cat "$out/over.log")"
[ "$before" = "$(md5sum "${files[@]}")" ] || fail "the refused run changed the run it was refused over"
mkdir "$out/abandoned"
cp "$out/evals/train.csv" "$out/evals/eval.csv" "$out/abandoned/"
"$train" "${common[@]}" --out "$out/abandoned" --set train.total_env_steps=2000 \
  --set train.eval_every_env_steps=2000 --set train.eval_episodes=1 >"$out/abandoned.log" 2>&1 ||
  fail "the fresh run over an abandoned attempt failed"
grep -q "earlier attempt that left no checkpoint" "$out/abandoned.log" ||
  fail "the dropped rows were not said"
[ "$(returns "$out/abandoned")" = "$(returns "$out/evals" | head -2)" ] ||
  fail "train.csv after a fresh start over old rows: $(returns "$out/abandoned" | tr '\n' '|')"
evals_to() { awk -F, -v last="$2" 'NR == 1 || $1 <= last' "$1/eval.csv"; }
[ "$(cat "$out/abandoned/eval.csv")" = "$(evals_to "$out/evals" 2000)" ] ||
  fail "eval.csv after a fresh start over old rows: $(cat "$out/abandoned/eval.csv")"
echo "PASS: the same 4 episodes with and without the resume at 2000 env steps; weights kept; the last eval goes on; a fresh run is refused over a checkpoint and drops an abandoned attempt's rows"
