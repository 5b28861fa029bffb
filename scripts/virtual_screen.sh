# Sourced by the screenshot scripts: the installed package in the environment, a virtual display
# (Xvfb, WIDTHxHEIGHT) and a ROS master port of the capture's own, so that a capture never meets
# a user's screen or master. Sets DISPLAY, ROS_MASTER_URI, `port` and `xvfb` (its pid: the
# caller's cleanup kills it).
#   . "$here/virtual_screen.sh" 1600x1000
. "$(dirname "${BASH_SOURCE[0]}")/env.sh" >/dev/null
prospec_source_install
port=$((11500 + RANDOM % 400))
export DISPLAY=":$((70 + RANDOM % 29))" ROS_MASTER_URI="http://localhost:$port"
Xvfb "$DISPLAY" -screen 0 "${1}x24" >/dev/null 2>&1 &
xvfb=$!
