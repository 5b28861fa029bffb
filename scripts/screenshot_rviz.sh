#!/usr/bin/env bash
# The README's rviz picture, reproducibly: a virtual display (Xvfb), train.launch with rviz
# resumed from a checkpoint (a trained agent: its imagined and realised tracks), a capture of
# the whole screen after WAIT seconds.
#   scripts/screenshot_rviz.sh CHECKPOINT_DIR OUT.png [WAIT_S] [launch args...]
# e.g. scripts/screenshot_rviz.sh runs/imagination_walker/autosave docs/screenshot_rviz.png 90 \
#        obs:=state profile:=$PWD/config/profiles/cpu_state.yaml
# A checkpoint at its run's end (train.total_env_steps reached) ends the launch at once (the final
# evaluation, then exit): the picture is black. Give such a run more steps, e.g.
#   'overrides:=[train.total_env_steps=200000]'.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
checkpoint="$(realpath "$1")"
out="$(realpath -m "$2")"
wait_s="${3:-90}"
shift $(($# < 3 ? $# : 3))
. "$here/virtual_screen.sh" 1600x1000
run_dir="$(mktemp -d /tmp/prospec_screenshot_XXXX)"
cleanup() { kill -INT "${launch:-0}" 2>/dev/null || true; sleep 5; kill "$xvfb" 2>/dev/null || true; }
trap cleanup EXIT
roslaunch -p "$port" "$here/../launch/train.launch" rviz:=true resume:="$checkpoint" run_dir:="$run_dir" \
  task:=walker_walk "$@" >"$run_dir/launch.log" 2>&1 &
launch=$!
sleep "$wait_s"
# rviz opens at 1280x800 in the top-left corner of the screen.
import -window root -crop 1280x800+0+0 +repage "$out"
echo "wrote $out (launch log: $run_dir/launch.log)"
