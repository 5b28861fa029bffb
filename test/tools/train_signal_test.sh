#!/usr/bin/env bash
# prospec_train stops promptly on SIGINT / SIGTERM (issue 12): started with the tiny test
# config and 1000-step episodes, signalled mid-episode, it must exit within a few seconds with
# a checkpoint from which --resume continues (and stops as promptly again).
#   train_signal_test.sh <prospec_train> <source dir> [slow]
# slow: updates of tens of seconds here (a 3 x 2048 state encoder at batch 8192), far longer
# than the limit: the signal comes mid-update, which the stop abandons instead of waiting for it
# (issue 27; the update is owed and runs after the resume).
set -euo pipefail
train="$1"
src="$2"
mode="${3:-fast}"
limit="${PROSPEC_STOP_LIMIT_S:-5}"
slow=()
if [ "$mode" = slow ]; then
  slow=(--set network.state_hidden_dim=2048 --set network.state_hidden_layers=3
        --set sac.batch_size=8192)
  limit="${PROSPEC_STOP_LIMIT_S:-8}"
fi
out="$(mktemp -d /tmp/prospec_train_signal.XXXXXX)"
trap 'rm -rf "$out"' EXIT
fail() { echo "FAIL: $*"; echo "--- log:"; cat "$out/log" 2>/dev/null || true; exit 1; }

# Runs prospec_train with "$@" in the background, waits until the shell condition `ready`
# holds (the run is training), sends `signal` 2 s later, and checks that it exits within
# $limit s, mid-episode, with a checkpoint. Sets stopped_at.
run_and_signal() {
  local signal="$1" ready="$2"
  shift 2
  "$train" "$@" >"$out/log" 2>&1 &
  local pid=$!
  # The wait until training runs is not what is measured: a slow-mode resume (3 x 2048 networks
  # and their optimiser state to read and check) took over 120 s on a loaded 2-core machine.
  local deadline=$((SECONDS + 300))
  until eval "$ready"; do
    kill -0 "$pid" 2>/dev/null || fail "prospec_train exited before: $ready"
    [ "$SECONDS" -lt "$deadline" ] || { kill -9 "$pid"; fail "not within 300 s: $ready"; }
    sleep 0.2
  done
  sleep 2  # well inside an episode: 1000 agent steps take longer than this
  local start end rc=0
  start=$(date +%s.%N)
  kill "-$signal" "$pid"
  local waited=0
  while kill -0 "$pid" 2>/dev/null; do
    sleep 0.1
    waited=$((waited + 1))
    if [ "$waited" -gt $((limit * 10 * 4)) ]; then kill -9 "$pid"; fail "still running"; fi
  done
  wait "$pid" || rc=$?
  end=$(date +%s.%N)
  local took
  took=$(awk -v a="$start" -v b="$end" 'BEGIN { printf "%.2f", b - a }')
  echo "SIG$signal: exited (rc $rc) after $took s"
  [ "$rc" -eq 0 ] || fail "exit status $rc after SIG$signal"
  awk -v t="$took" -v l="$limit" 'BEGIN { exit !(t < l) }' || fail "took $took s to stop (limit $limit s)"
  stopped_at=$(sed -n 's/^stopped at \([0-9]*\) env steps.*/\1/p' "$out/log")
  [ -n "$stopped_at" ] || fail "no 'stopped at' line"
  [ $((stopped_at % 1000)) -ne 0 ] || fail "stopped at an episode boundary ($stopped_at): not a mid-episode test"
  [ -f "$out/run/checkpoint/state.pt" ] || fail "no checkpoint"
}

run_and_signal INT '[ -f "$out/run/config.yaml" ]' \
  --config "$src/test/agent/small_state.yaml" --out "$out/run" \
  --set env.action_repeat=1 --set train.total_env_steps=1000000 \
  --set train.eval_every_env_steps=1000000 --set train.eval_episodes=0 \
  --set train.log_every_episodes=1 --set train.checkpoint_every_env_steps=0 "${slow[@]}"
first="$stopped_at"
echo "first run stopped mid-episode at $first env steps"

run_and_signal TERM 'grep -q "^resumed from" "$out/log"' --resume "$out/run/checkpoint"
grep -q "^resumed from .* at $first env steps" "$out/log" || fail "resume did not start at $first"
[ "$stopped_at" -gt "$first" ] || fail "the resumed run did not step ($stopped_at <= $first)"
echo "resumed run went on from $first to $stopped_at env steps and stopped mid-episode: OK ($mode updates)"
