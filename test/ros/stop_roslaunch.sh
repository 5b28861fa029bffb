# Sourced by the roslaunch tests: stop_roslaunch PID TENTHS ends a roslaunch started in the
# background. Ctrl-C first: roslaunch then ends the nodes and the master it started (its
# escalation takes up to 17 s); after TENTHS tenths of a second still there, SIGKILL to its
# children and to it (SIGKILL to roslaunch alone would leave them running).
stop_roslaunch() {
  local pid="$1" tenths="$2"
  if [ -n "$pid" ] && kill -0 "$pid" 2>/dev/null; then
    kill -INT "$pid"
    for _ in $(seq "$tenths"); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.1
    done
    if kill -0 "$pid" 2>/dev/null; then
      pkill -9 -P "$pid" || true
      kill -9 "$pid" || true
    fi
  fi
}
