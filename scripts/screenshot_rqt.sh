#!/usr/bin/env bash
# docs/screenshot_rqt.png: rqt_reconfigure and rqt_robot_monitor on a running train.launch (the
# agent's live settings, the agent's and the simulator's /diagnostics), under a virtual display.
#   scripts/screenshot_rqt.sh RQT_SRC OUT.png [WAIT_S] [launch args...]
# rqt is packaged in neither Debian 12 nor 13, so RQT_SRC is a folder of the ROS 1 sources of
# python_qt_binding, qt_gui_core (melodic-devel), rqt (kinetic-devel), rqt_console,
# rqt_reconfigure (master) and rqt_robot_monitor (ros1) from github.com/ros-visualization; they
# are pure Python here (the C++ plugin bindings are not needed) and run from their src/ folders
# with python3-pyqt5 and xdotool (Debian) installed.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
src="$(realpath "$1")"
out="$(realpath -m "$2")"
wait_s="${3:-40}"
shift $(($# < 3 ? $# : 3))
python_path=""
for d in python_qt_binding qt_gui_core/qt_gui qt_gui_core/qt_gui_py_common qt_gui_core/qt_dotgraph \
  rqt/rqt_gui rqt/rqt_gui_py rqt/rqt_py_common rqt_console rqt_reconfigure rqt_robot_monitor; do
  [ -d "$src/$d/src" ] || { echo "screenshot_rqt: no $src/$d/src (see this script's header)" >&2; exit 2; }
  python_path="$python_path:$src/$d/src"
done
. "$here/virtual_screen.sh" 1500x900  # before the paths below: ROS's setup resets them
export PYTHONPATH="${python_path#:}:${PYTHONPATH:-}" ROS_PACKAGE_PATH="$src:${ROS_PACKAGE_PATH:-}"
run_dir="$(mktemp -d /tmp/prospec_rqt_XXXX)"
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  kill -INT "${launch:-0}" 2>/dev/null || true; sleep 5; kill "$xvfb" 2>/dev/null || true
}
trap cleanup EXIT
roslaunch -p "$port" "$here/../launch/train.launch" task:=cartpole_swingup obs:=state \
  run_dir:="$run_dir" "$@" >"$run_dir/launch.log" 2>&1 &
launch=$!
sleep 15
# rqt_gui's standalone mode, one window per plugin (the plugin's own arguments after --args).
python3 -c "import sys; from rqt_gui.main import Main; sys.exit(Main().main(sys.argv, \
standalone='rqt_reconfigure', plugin_argument_provider=__import__('rqt_reconfigure.param_plugin', \
fromlist=['ParamPlugin']).ParamPlugin.add_arguments))" prospec >"$run_dir/rqt_reconfigure.log" 2>&1 &
pids+=($!)
python3 -c "import sys; from rqt_gui.main import Main; sys.exit(Main().main(sys.argv, \
standalone='rqt_robot_monitor.robot_monitor_plugin.RobotMonitorPlugin'))" \
  >"$run_dir/rqt_robot_monitor.log" 2>&1 &
pids+=($!)
sleep "$wait_s"
# No window manager: place and size the two windows by hand.
place() {  # place NAME X Y W H
  local id
  id="$(xdotool search --name "$1" | head -1)" || true
  [ -n "$id" ] || { echo "screenshot_rqt: no window named '$1' (logs in $run_dir)" >&2; return 1; }
  xdotool windowsize "$id" "$4" "$5" windowmove "$id" "$2" "$3"
}
place "rqt_reconfigure__Param" 0 0 760 900
place "rqt_robot_monitor__RobotMonitor" 770 0 730 900
sleep 3
# Open the robot monitor's tree: select its first row ("prospec"), then Qt's expand-all key.
xdotool mousemove 820 473 click 1 key asterisk
sleep 3
import -window root "$out"
echo "wrote $out (logs in $run_dir)"
