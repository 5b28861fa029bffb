#!/usr/bin/env bash
# Run here (a Debian 12 machine with network): downloads the Debian 12 .debs a ROS-free build of
# prospec_train needs that the GPU machine lacks (it has CUDA PyTorch, CMake, ninja and a compiler,
# but no MuJoCo, yaml-cpp, CLI11, Eigen, gtest or GL headers) into .device/debs/ (ignored by git;
# name it in the device run's carry). scripts/device/gpu_run.sh unpacks them there into a prefix.
# Idempotent: files already there are kept. Prints the bundle's size.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
dest="$root/.device/debs"
mkdir -p "$dest"

PACKAGES=(
  # MuJoCo 2.2 and what libmujoco.so links (its CMake config also wants libqhull_r's headers)
  libmujoco-dev libmujoco2.2.2 libccd2 liblodepng0 libqhull-r8.0 libtinyxml2-9 libqhull-dev
  libyaml-cpp-dev libyaml-cpp0.7 libcli11-dev libeigen3-dev libgtest-dev
  # headers: GL (MuJoCo's find_dependency(OpenGL), GL/gl.h), EGL, OSMesa (osmesa.h only)
  libgl-dev libglx-dev libegl-dev libosmesa6-dev
  # glvnd's loaders, used there only where the machine has no libEGL.so.1 of its own
  libegl1 libgl1 libglx0 libglvnd0 libopengl0
)
cd "$dest"
# As root, apt's sandbox user cannot write here: download as root (a plain user needs nothing).
sandbox=()
if [ "$(id -u)" -eq 0 ]; then sandbox=(-o APT::Sandbox::User=root); fi
for p in "${PACKAGES[@]}"; do
  if ! ls "${p}"_*.deb >/dev/null 2>&1; then nice -n 19 apt-get download -q "${sandbox[@]}" "$p" >/dev/null; fi
done
# One version per package: a re-run after an apt update would otherwise leave two.
count=$(ls ./*.deb | wc -l)
[ "$count" -eq ${#PACKAGES[@]} ] || {
  echo "fetch_debs: $count .debs in $dest for ${#PACKAGES[@]} packages: remove the stale ones" >&2
  exit 1
}
echo "fetch_debs: ${#PACKAGES[@]} packages, $(du -sh "$dest" | cut -f1) in $dest" \
  "($(du -sb "$dest" | cut -f1) bytes)"
