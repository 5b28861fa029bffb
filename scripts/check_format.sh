#!/usr/bin/env bash
# Fails when a C++ file does not follow .clang-format (run as a CTest test).
set -euo pipefail
cd "$(dirname "$0")/.."
bad=0
while IFS= read -r -d '' f; do
  if ! clang-format --dry-run --Werror "$f" >/dev/null 2>&1; then
    echo "not formatted: $f (clang-format -i $f)"
    bad=1
  fi
done < <(git ls-files -z '*.cpp' '*.h' 2>/dev/null || find src include test bench -name '*.[ch]*' -print0)
exit "$bad"
