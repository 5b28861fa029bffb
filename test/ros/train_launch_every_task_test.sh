#!/usr/bin/env bash
# Every task of the task table (prospec_train --tasks) starts through train.launch from state,
# with the launch file's defaults, and learns: the agent's progress line shows an update. A
# task whose simulator repeats actions otherwise than its config (walker_stand and walker_run
# once did) ends at its start with "config env.action_repeat is 4 but the simulator repeats 2".
# The evaluation at 0 env steps is skipped (train.eval_episodes=0) to keep this short.
# Runs its own master on a free port (other ROS work on this machine is left alone).
#   train_launch_every_task_test.sh <source dir> <prospec_train>   (in the package's environment)
set -euo pipefail
src="$1"
train="$2"
limit="${PROSPEC_FIRST_UPDATE_LIMIT_S:-90}"
out="$(mktemp -d /tmp/prospec_every_task.XXXXXX)"
lpid=""
# shellcheck source=stop_roslaunch.sh
. "$(dirname "${BASH_SOURCE[0]}")/stop_roslaunch.sh"
stop_launch() {
  stop_roslaunch "$lpid" 250
  lpid=""
}
trap 'stop_launch; rm -rf "$out"' EXIT

port=$(python3 -c 'import socket; s = socket.socket(); s.bind(("", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI="http://localhost:$port" ROS_HOME="$out/ros" ROS_LOG_DIR="$out/log"

mapfile -t tasks < <("$train" --tasks | awk '{print $1}')
[ "${#tasks[@]}" -ge 8 ] || { echo "FAIL: prospec_train --tasks lists ${#tasks[@]} tasks"; exit 1; }
fails=0
for task in "${tasks[@]}"; do
  log="$out/$task.out"
  roslaunch -p "$port" --screen "$src/launch/train.launch" task:="$task" obs:=state \
    run_dir:="$out/run_$task" overrides:="[train.eval_episodes=0]" >"$log" 2>&1 &
  lpid=$!
  start=$SECONDS
  result=""
  while [ -z "$result" ]; do
    if grep -q 'prospec_agent: env steps.* [1-9][0-9]* updates' "$log"; then
      result="ok"
    elif ! kill -0 "$lpid" 2>/dev/null || grep -q 'FATAL' "$log"; then
      result="ended"
    elif [ $((SECONDS - start)) -ge "$limit" ]; then
      result="timeout"
    else
      sleep 0.5
    fi
  done
  stop_launch
  if [ "$result" = ok ]; then
    echo "ok: $task learns through train.launch ($((SECONDS - start)) s)"
  else
    echo "FAIL: $task through train.launch: $result before its first update; the launch said:"
    grep -E 'FATAL|ERROR|prospec_agent' "$log" | tail -n 5
    fails=$((fails + 1))
  fi
done
[ "$fails" -eq 0 ] || { echo "$fails task(s) failed"; exit 1; }
echo "all ${#tasks[@]} tasks learn through train.launch"
