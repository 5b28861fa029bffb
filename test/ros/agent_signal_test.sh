#!/usr/bin/env bash
# The agent node under roslaunch (issue 12, points 4 and 5), with roslaunch's stdout going to a
# file (test/ros/agent_signal.launch: train.launch, tiny config, 1000-step episodes):
#  - its progress lines reach that file as they happen (a new one about every 0.5 s while it
#    runs; block-buffered stdout would bring them in bursts of ~4 KB, tens of lines at once);
#  - Ctrl-C (SIGINT to roslaunch, passed on to the nodes; roslaunch escalates to SIGTERM after
#    15 s and then to SIGKILL) and SIGTERM straight to the agent both end it mid-episode within
#    $PROSPEC_STOP_LIMIT_S s (default 8), without escalation, with an autosave that
#    resume:=latest loads at the step it stopped;
#  - a fresh start in the same run dir moves the earlier run aside whole (agent/earlier_run.h).
# Runs its own master on a free port (other ROS work on this machine is left alone).
#   agent_signal_test.sh <source dir> [slow]   (in the package's environment: devel or install)
# slow: updates of several seconds each (a 3 x 2048 state encoder at batch 4096, 5-10 s per
# update on one core here): each signal comes while an update runs, and the stop must not wait
# for it (the update is abandoned, issue 27) to be in time.
set -euo pipefail
src="$1"
mode="${2:-fast}"
limit="${PROSPEC_STOP_LIMIT_S:-8}"
overrides="[env.action_repeat=1]"
if [ "$mode" = slow ]; then
  overrides="[env.action_repeat=1, network.state_hidden_dim=2048, network.state_hidden_layers=3, sac.batch_size=4096]"
fi
out="$(mktemp -d /tmp/prospec_agent_signal.XXXXXX)"
lpid=""
# shellcheck source=stop_roslaunch.sh
. "$(dirname "${BASH_SOURCE[0]}")/stop_roslaunch.sh"
cleanup() {
  stop_roslaunch "$lpid" 200
  rm -rf "$out"
}
trap cleanup EXIT
fail() {
  echo "FAIL: $*"
  echo "--- roslaunch output:"
  tail -n 60 "$out/launch.out" 2>/dev/null || true
  exit 1
}

port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://localhost:$port" ROS_HOME="$out/ros" ROS_LOG_DIR="$out/log"

progress_lines() { grep -c 'prospec_agent: env steps' "$out/launch.out" || true; }
# env steps of the latest progress line
latest_progress() {
  sed -n 's/.*prospec_agent: env steps \([0-9]*\)\/.*/\1/p' "$out/launch.out" | tail -n 1
}
agent_pid() { { rosnode info /prospec 2>/dev/null || true; } | sed -n 's/^Pid: //p'; }

# Starts roslaunch (stdout and stderr to $out/launch.out) and waits until the agent trains.
start() {
  # the previous run's output moves away first (else its lines would count for this one)
  [ -f "$out/launch.out" ] && mv "$out/launch.out" "$out/launch.$SECONDS.out"
  roslaunch -p "$port" --screen "$src/test/ros/agent_signal.launch" run_dir:="$out/run" \
    overrides:="$overrides" "$@" >"$out/launch.out" 2>&1 &
  lpid=$!
  local deadline=$((SECONDS + 120))
  until grep -q 'prospec_agent: env steps.*env steps/s' "$out/launch.out" 2>/dev/null; do
    kill -0 "$lpid" 2>/dev/null || fail "roslaunch ended before the agent trained"
    [ "$SECONDS" -lt "$deadline" ] || fail "the agent did not train within 120 s"
    sleep 0.2
  done
  apid=$(agent_pid)
  [ -n "$apid" ] || fail "no pid for /prospec"
}

# Waits until process $1 is gone; sets took (s since $2, date +%s.%N).
wait_gone() {
  local pid="$1" start="$2" n=0
  while kill -0 "$pid" 2>/dev/null; do
    sleep 0.05
    n=$((n + 1))
    [ "$n" -lt $((limit * 20 * 3)) ] || fail "pid $pid still running $((limit * 3)) s after the signal"
  done
  took=$(awk -v a="$start" -v b="$(date +%s.%N)" 'BEGIN { printf "%.2f", b - a }')
}

# Checks what a stop left: in time, no escalation, the agent's autosave on the way out.
check_stop() {
  local what="$1"
  echo "$what: the agent exited after $took s"
  awk -v t="$took" -v l="$limit" 'BEGIN { exit !(t < l) }' || fail "$what: took $took s (limit $limit s)"
  # roslaunch must also be done (it ends the master it started) before the next start
  local n=0
  while kill -0 "$lpid" 2>/dev/null; do
    sleep 0.1
    n=$((n + 1))
    [ "$n" -lt 300 ] || fail "$what: roslaunch still running 30 s later"
  done
  wait "$lpid" || true
  lpid=""
  ! grep -q '\[prospec-[0-9]*\] escalating' "$out/launch.out" || fail "$what: roslaunch escalated"
  grep -q 'prospec_agent: shutting down (autosaving)' "$out/launch.out" ||
    fail "$what: no 'shutting down' line"
  stopped_at=$(sed -n 's/.*prospec_agent: stopped at \([0-9]*\) agent steps, autosaved to .*/\1/p' \
    "$out/launch.out")
  [ -n "$stopped_at" ] || fail "$what: no 'stopped at ... autosaved' line"
  [ -f "$out/run/autosave/state.pt" ] || fail "$what: no autosave/state.pt"
  # action repeat 1: env steps are agent steps
  [ "$stopped_at" -ge "$printed" ] || fail "$what: stopped at $stopped_at < $printed printed before"
  [ $((stopped_at % 1000)) -ne 0 ] || fail "$what: stopped at an episode boundary: not mid-episode"
  # A slow update is no fault: until the signal the simulator resends quietly while the agent
  # says it is busy (after it, the stopping agent answers no more, and a warning is right).
  local warned
  warned=$(head -n "$lines_at_signal" "$out/launch.out" | grep -c 'mujoco_sim: no valid answer' || true)
  [ "$warned" -eq 0 ] || fail "$what: the simulator warned of a missing answer while the agent was updating"
}

# Resumes from the autosave, which must hold the $stopped_at agent steps of the stop; sets
# resumed_at.
resume_from_autosave() {
  start resume:=latest
  resumed_at=$(sed -n 's/.*prospec_agent: resumed from .*autosave at \([0-9]*\) agent steps.*/\1/p' \
    "$out/launch.out")
  [ -n "$resumed_at" ] || fail "no 'resumed from ... autosave' line"
  [ "$resumed_at" -eq "$stopped_at" ] || fail "resumed at $resumed_at, stopped at $stopped_at"
  echo "resumed from the autosave at $resumed_at agent steps, where it stopped"
}

# updates of the latest progress line
latest_updates() {
  sed -n 's/.*prospec_agent: env steps .* | \([0-9]*\) updates | .*/\1/p' "$out/launch.out" | tail -n 1
}
# slow mode: until $1 more updates than now have finished, then 1 s into the next one
into_an_update() {
  [ "$mode" = slow ] || return 0
  local want=$(($(latest_updates || echo 0) + $1)) deadline=$((SECONDS + 120))
  until [ "$(latest_updates)" -ge "$want" ] 2>/dev/null; do
    kill -0 "$apid" 2>/dev/null || fail "the agent ended"
    [ "$SECONDS" -lt "$deadline" ] || fail "no $1 updates within 120 s"
    sleep 0.2
  done
  sleep 1
}

# Signals the run (slow mode: $1 updates in, then 1 s into the next) with SIG$2 to pid $3 and
# waits until the agent is gone; sets what check_stop reads (printed, lines_at_signal, took).
stop_with() {
  into_an_update "$1"
  printed=$(latest_progress)
  lines_at_signal=$(wc -l < "$out/launch.out")
  local t0
  t0=$(date +%s.%N)
  kill -"$2" "$3"
  wait_gone "$apid" "$t0"
}

# 1. A fresh run: progress lines as they happen.
start
first=$(progress_lines)
gaps=0
prev=$first
for _ in $(seq 20); do  # 5 s, sampled every 0.25 s
  sleep 0.25
  now=$(progress_lines)
  if [ "$now" -eq "$prev" ]; then gaps=$((gaps + 1)); else gaps=0; fi
  [ "$gaps" -lt 8 ] || fail "no new progress line in the file for 2 s"
  prev=$now
done
[ $((prev - first)) -ge 5 ] || fail "only $((prev - first)) progress lines in 5 s (one per 0.5 s expected)"
echo "stdout to a file: $((prev - first)) progress lines arrived in 5 s, none more than 2 s apart"

# 2. Ctrl-C: SIGINT to roslaunch.
stop_with 2 INT "$lpid"
check_stop "SIGINT to roslaunch"
resume_from_autosave

# 3. SIGTERM to the agent itself (it is required: roslaunch then ends the rest).
until [ "$(latest_progress)" -gt "$resumed_at" ]; do
  kill -0 "$apid" 2>/dev/null || fail "the resumed agent ended"
  sleep 0.2
done
sleep 1
stop_with 1 TERM "$apid"
grep -A1 'REQUIRED process \[prospec-[0-9]*\] has died' "$out/launch.out" |
  grep -q 'process has finished cleanly' || fail "SIGTERM: the agent's exit was not clean"
check_stop "SIGTERM to the agent"
before="$resumed_at"
resume_from_autosave
[ "$resumed_at" -gt "$before" ] || fail "the second autosave ($resumed_at) is not later than $before"
stop_with 1 INT "$lpid"
check_stop "SIGINT to roslaunch, resumed run"

# 4. A fresh start (no resume) in the same run dir: the earlier run moves aside whole, its
#    autosave as the stop left it, and the new run starts in an empty run dir (it used to append
#    to the earlier run's CSVs and replace its autosave when it stopped).
earlier_sum=$(md5sum < "$out/run/autosave/state.pt")
start
moved=$(sed -n "s|.*prospec_agent: a fresh run: the earlier run in $out/run moved to \([^ ]*\) whole.*|\1|p" \
  "$out/launch.out")
[ -n "$moved" ] || fail "fresh start: no 'the earlier run ... moved to' line"
[ "$(md5sum < "$moved/autosave/state.pt")" = "$earlier_sum" ] ||
  fail "fresh start: $moved/autosave/state.pt is not the earlier run's autosave"
! grep -q 'prospec_agent: resumed from' "$out/launch.out" || fail "fresh start: it resumed"
[ ! -e "$out/run/autosave" ] || fail "fresh start: $out/run holds an autosave before its first"
stop_with 1 INT "$lpid"
check_stop "SIGINT to roslaunch, fresh run over the earlier one"
[ "$(md5sum < "$moved/autosave/state.pt")" = "$earlier_sum" ] ||
  fail "the fresh run's stop changed the earlier run's autosave"
echo "fresh start: the earlier run moved to $(basename "$moved") whole, its autosave unchanged"
echo "OK ($mode updates): each stop mid-episode, within $limit s, at the step its autosave resumes from"
