#!/usr/bin/env bash
# ThreadSanitizer check of the agent (issue: "a thread sanitizer build of the agent runs the same
# test without reports"). Builds the agent, the simulator and their tests with -fsanitize=thread
# in build/tsan, runs the runtime gtest (learner thread, acting thread, checkpoint loads while
# running, async mode) and the agent rostest (simulator + agent over ROS, every service) under
# TSAN, then sorts the reports with test/tsan/tsan_reports.py: any report in our code fails.
# Debian's roscpp/rosconsole/log4cxx/tf2 are not TSAN-built; reports inside them are listed as
# foreign (counted, not failed): see the script's docstring for the rule.
#   scripts/test_tsan.sh            (scripts/test.sh runs it after CTest; PROSPEC_SKIP_TSAN=1 skips)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/env.sh"
build="${PROSPEC_TSAN_BUILD:-$PROSPEC_ROOT/build/tsan}"
logs="$build/tsan_logs"
mkdir -p "$build"
touch "$build/COLCON_IGNORE" "$build/CATKIN_IGNORE"
cd "$build"
cmake "$PROSPEC_ROOT" -DPROSPEC_TSAN=ON -DCMAKE_BUILD_TYPE=RelWithDebInfo > cmake.log
cmake --build . --target prospec_agent mujoco_sim agent_test_node test_agent_runtime \
  -- -j"${PROSPEC_JOBS:-$(nproc)}" > build.log
rm -rf "$logs" && mkdir -p "$logs"
# exitcode=0: reports are judged below, not by each process's exit status.
export TSAN_OPTIONS="log_path=$logs/report exitcode=0 second_deadlock_stack=1"
# One libtorch thread per learner (system.learner_threads auto reads it): Debian's libgomp is not
# a TSAN build, so its worker threads' synchronisation is invisible to TSAN; the runs checked
# here are the ones our own threads (acting, learner, ROS callbacks) make.
export OMP_NUM_THREADS=1
status=0
./devel/lib/prospec/test_agent_runtime || status=1
(
  set +u
  . "$build/devel/setup.sh"
  set -u
  for node in prospec_agent mujoco_sim; do  # roslaunch must start the TSAN builds
    found="$(catkin_find --first-only --libexec prospec "$node")"
    if [ "$found" != "$build/devel/lib/prospec/$node" ]; then
      echo "test_tsan: roslaunch would start $found, not the TSAN build" >&2
      exit 1
    fi
  done
  rostest prospec agent_node.test
) || status=1
python3 "$PROSPEC_ROOT/test/tsan/tsan_reports.py" "$logs/report" || status=1
exit $status
