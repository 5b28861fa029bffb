#!/usr/bin/env bash
# One live run per --out: a second prospec_train into a running run's directory (fresh or
# --resume) is refused in one line naming the first, and changes nothing of it: the first goes
# on and its rows keep growing; once it has ended (SIGKILL here), its directory can be resumed.
#   train_run_dir_lock_test.sh <prospec_train> <source dir>
set -euo pipefail
train="$1"
src="$2"
out="$(mktemp -d /tmp/prospec_train_lock.XXXXXX)"
pid=""
trap '[ -n "$pid" ] && kill -9 "$pid" 2>/dev/null; rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; echo "--- first run's log:"; tail -n 20 "$out/first.log" || true; exit 1; }
common=(--config "$src/test/agent/small_state.yaml" --set env.action_repeat=1
        --set train.total_env_steps=1000000 --set train.eval_episodes=0
        --set train.checkpoint_every_env_steps=1000 --set train.log_every_episodes=1)

"$train" "${common[@]}" --out "$out/run" >"$out/first.log" 2>&1 &
pid=$!
deadline=$((SECONDS + 120))
until [ -f "$out/run/checkpoint/state.pt" ]; do
  kill -0 "$pid" 2>/dev/null || fail "the first run ended"
  [ "$SECONDS" -lt "$deadline" ] || fail "no checkpoint within 120 s"
  sleep 0.2
done
rows_before=$(wc -l <"$out/run/train.csv")

for second in fresh resume; do
  if [ "$second" = fresh ]; then
    args=("${common[@]}" --out "$out/run")
  else
    args=(--resume "$out/run/checkpoint")
  fi
  set +e
  "$train" "${args[@]}" >"$out/second.log" 2>&1
  rc=$?
  set -e
  [ "$rc" -ne 0 ] || fail "the second run ($second) was not refused"
  lines=$(wc -l <"$out/second.log")
  grep -q "is in use by a live run (pid $pid " "$out/second.log" ||
    fail "the $second refusal does not name the first run: $(cat "$out/second.log")"
  [ "$lines" -eq 1 ] || fail "the $second refusal is $lines lines: $(cat "$out/second.log")"
  echo "ok: a second run ($second) is refused: $(cat "$out/second.log")"
done

kill -0 "$pid" 2>/dev/null || fail "the first run ended after the refusals"
deadline=$((SECONDS + 120))
until [ "$(wc -l <"$out/run/train.csv")" -gt "$rows_before" ]; do
  kill -0 "$pid" 2>/dev/null || fail "the first run ended after the refusals"
  [ "$SECONDS" -lt "$deadline" ] || fail "the first run's train.csv stopped growing"
  sleep 0.5
done
rows_after=$(wc -l <"$out/run/train.csv")
echo "ok: the first run goes on ($rows_before -> $rows_after rows)"

kill -9 "$pid"
wait "$pid" 2>/dev/null || true
pid=""
"$train" --resume "$out/run/checkpoint" --set train.total_env_steps=1 >"$out/resume.log" 2>&1 ||
  { cat "$out/resume.log"; fail "the killed run's directory could not be resumed"; }
echo "ok: after the first run was killed, its directory resumes"
