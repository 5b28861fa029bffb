#!/usr/bin/env bash
# The TSAN report triage must fail on a real race of ours and pass reports inside uninstrumented
# libraries. The samples are reports of our first TSAN run (recorded in /work/main): the stats
# timer reading the observation stamp the observation callback wrote (a real race, since fixed),
# and two roscpp-internal reports.
set -u
here="$(cd "$(dirname "$0")" && pwd)"
triage=(python3 "$here/tsan_reports.py")
"${triage[@]}" "$here/samples/ours" --root /work/main > /dev/null
[ $? -eq 1 ] || { echo "selftest: the race in samples/ours.report was not reported" >&2; exit 1; }
"${triage[@]}" "$here/samples/foreign" --root /work/main > /dev/null ||
  { echo "selftest: roscpp-internal reports were counted as ours" >&2; exit 1; }
echo "selftest: ok"
