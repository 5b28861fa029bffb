#!/usr/bin/env bash
# Checks the README's commands on a fresh Debian release: debootstraps a minimal chroot of it,
# copies this working tree in (tracked and untracked, not ignored, files) and runs, as root in
# there, scripts/setup.sh, scripts/build.sh and the README's test command (scripts/test.sh),
# timing each. The outcome goes to stdout and to <chroot>.log.
#   scripts/check_release_chroot.sh <bookworm|trixie> [setup|build|test]
# The optional stage says how far to go (default test, the whole suite: hours on 2 cores).
# Environment: PROSPEC_CHROOT_DIR (default /var/tmp/prospec-chroot-<release>; an existing one is
# reused, so a second run skips debootstrap), PROSPEC_MIRROR (default http://deb.debian.org/debian),
# PROSPEC_CUDA=1 (setup.sh --cuda). Needs root and debootstrap. Everything runs under nice -n 19.
set -euo pipefail

release="${1:-}"
stage="${2:-test}"
case "$release" in bookworm | trixie) ;; *)
  echo "usage: $0 <bookworm|trixie> [setup|build|test]" >&2; exit 2 ;;
esac
case "$stage" in setup | build | test) ;; *)
  echo "check_release_chroot: stage must be setup, build or test, got '$stage'" >&2; exit 2 ;;
esac
[ "$(id -u)" -eq 0 ] || { echo "check_release_chroot: run as root (debootstrap, chroot)" >&2; exit 1; }
command -v debootstrap >/dev/null || {
  echo "check_release_chroot: needs debootstrap (apt-get install debootstrap)" >&2; exit 1; }

here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/.." && pwd)"
dir="${PROSPEC_CHROOT_DIR:-/var/tmp/prospec-chroot-$release}"
mirror="${PROSPEC_MIRROR:-http://deb.debian.org/debian}"
log="$dir.log"
: >"$log"
record() { echo "check_release_chroot $release: $*" | tee -a "$log"; }

mounted=()
cleanup() {
  for ((i = ${#mounted[@]} - 1; i >= 0; i--)); do umount -l "${mounted[i]}" 2>/dev/null || true; done
}
trap cleanup EXIT

# run_stage NAME COMMAND: runs COMMAND in the chroot, records ok/failed and seconds.
run_stage() {
  local name="$1" command="$2" start rc
  start=$(date +%s)
  set +e
  nice -n 19 chroot "$dir" /usr/bin/env -i HOME=/root TERM=dumb LANG=C.UTF-8 \
    PATH=/usr/sbin:/usr/bin:/sbin:/bin PROSPEC_JOBS="${PROSPEC_JOBS:-2}" \
    PROSPEC_CUDA="${PROSPEC_CUDA:-0}" \
    bash -c "cd /src/prospec && $command" 2>&1 | tee -a "$log.$name"
  rc=${PIPESTATUS[0]}
  set -e
  if [ "$rc" -eq 0 ]; then
    record "$name ok in $(($(date +%s) - start)) s"
  else
    record "$name FAILED (exit $rc) after $(($(date +%s) - start)) s; output: $log.$name"
    exit "$rc"
  fi
}

start=$(date +%s)
if [ ! -x "$dir/usr/bin/apt-get" ]; then
  nice -n 19 debootstrap --variant=minbase "$release" "$dir" "$mirror" >"$log.debootstrap" 2>&1 || {
    record "debootstrap FAILED after $(($(date +%s) - start)) s; output: $log.debootstrap"; exit 1; }
  record "debootstrap ok in $(($(date +%s) - start)) s"
else
  record "reusing the chroot in $dir"
fi
for m in proc sys dev dev/pts; do
  mkdir -p "$dir/$m"
  case "$m" in
    proc) mount -t proc proc "$dir/proc" ;;
    *) mount --bind "/$m" "$dir/$m" ;;
  esac
  mounted+=("$dir/$m")
done
cp /etc/resolv.conf "$dir/etc/resolv.conf"
# roslaunch needs the hostname to resolve.
grep -q "$(hostname)" "$dir/etc/hosts" 2>/dev/null || echo "127.0.0.1 localhost $(hostname)" >>"$dir/etc/hosts"

# The working tree as it is (what a clone of the branch would hold, plus uncommitted files).
rm -rf "$dir/src/prospec" && mkdir -p "$dir/src/prospec"
(cd "$root" && git ls-files -co --exclude-standard -z | tar --null -T - -cf -) |
  tar -xf - -C "$dir/src/prospec"
record "copied the working tree ($(cd "$root" && git rev-parse --short HEAD))"

run_stage setup "bash scripts/setup.sh"
[ "$stage" = setup ] && exit 0
run_stage build "bash scripts/build.sh"
[ "$stage" = build ] && exit 0
run_stage test "bash scripts/test.sh"
record "all stages ok, $(($(date +%s) - start)) s in all"
