#!/usr/bin/env bash
# Installs what is missing (scripts/setup.sh), then builds the package with colcon into
# build/ and install/ at the repository root. Extra arguments go to CMake.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
. "$here/env.sh"
bash "$here/setup.sh"
cd "$PROSPEC_ROOT"
jobs="${PROSPEC_JOBS:-$(nproc)}"
export MAKEFLAGS="-j$jobs"
colcon build --base-paths . --event-handlers console_direct+ \
  --cmake-args -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 "$@"
