#!/usr/bin/env bash
# The main job from nothing: set-up, build, then `roslaunch prospec train_walker.launch`.
# Arguments are passed to roslaunch, e.g. scripts/run.sh obs:=state rviz:=true
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/env.sh"
bash "$here/build.sh" >&2
prospec_source_install
exec roslaunch prospec train_walker.launch "$@"
