#!/usr/bin/env bash
# The whole test suite from nothing: set-up, build, then every gtest and rostest through CTest.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/env.sh"
bash "$here/build.sh"
prospec_source_install
cd "$PROSPEC_ROOT/build/prospec"
# Test binaries are built by the tests target of catkin; build them with both cores.
cmake --build . --target tests -- -j"${PROSPEC_JOBS:-$(nproc)}"
status=0
ctest --output-on-failure --no-tests=error --timeout 900 "$@" || status=$?
# CTest counts a gtest whose cases called GTEST_SKIP as passed: say each skip and its reason.
python3 "$here/list_skipped.py" "$PROSPEC_ROOT/build/prospec/test_results/prospec" || true
[ "$status" -eq 0 ] || exit "$status"
# The ThreadSanitizer build of the agent and its tests (a separate build, ~10 min on 2 cores).
if [ "${PROSPEC_SKIP_TSAN:-0}" != 1 ]; then
  bash "$here/test_tsan.sh"
else
  echo "test.sh: PROSPEC_SKIP_TSAN=1, the ThreadSanitizer check (scripts/test_tsan.sh) is skipped"
fi
