#!/usr/bin/env bash
# Installs every Debian package prospec needs, on Debian 12 (bookworm) or 13 (trixie).
# Non-interactive and idempotent; works as root or through sudo.
#   scripts/setup.sh [--cuda]    --cuda (or PROSPEC_CUDA=1): libtorch built for CUDA (trixie's
#                                contrib libtorch-cuda-dev; bookworm has none)
set -euo pipefail

cuda="${PROSPEC_CUDA:-0}"
for arg in "$@"; do
  case "$arg" in
    --cuda) cuda=1 ;;
    *) echo "setup.sh: unknown argument '$arg' (known: --cuda)" >&2; exit 2 ;;
  esac
done

codename="$(. /etc/os-release && echo "${VERSION_CODENAME:-}")"
case "$codename" in
  bookworm | trixie) ;;
  *) echo "setup.sh: Debian 12 (bookworm) or 13 (trixie) needed, this is '${codename:-unknown}'" >&2
     exit 1 ;;
esac

PACKAGES=(
  build-essential cmake git pkg-config clang-format
  ros-base ros-core-dev libroscpp-dev catkin python3-roslaunch python3-rostest
  librostest-dev ros-message-generation libstd-msgs-dev libsensor-msgs-dev
  libvisualization-msgs-dev libgeometry-msgs-dev libstd-srvs-dev libtrajectory-msgs-dev
  libmessage-filters-dev libdiagnostic-updater-dev libdiagnostic-msgs-dev
  libdiagnostic-aggregator-dev libdiagnostic-aggregator-tools  # /diagnostics_agg (rqt_robot_monitor)
  libimage-transport-dev libdynamic-reconfigure-config-init-mutex-dev python3-dynamic-reconfigure
  libtf2-dev libtf2-ros-dev libtf2-geometry-msgs-dev liburdfdom-dev
  ros-robot-state-publisher librobot-state-publisher-dev
  libmujoco-dev libqhull-dev
  # rendering: OSMesa, and EGL (headers, the glvnd loader, Mesa's EGL for surfaceless on a CPU)
  libosmesa6-dev libegl-dev libegl1 libegl-mesa0
  libopenblas0-pthread libeigen3-dev
  libyaml-cpp-dev libcli11-dev zlib1g-dev
  colcon python3-colcon-ros python3-colcon-cmake
  libgtest-dev libbenchmark-dev catkin-lint
  rviz xvfb imagemagick xauth
  # python message modules, for rostopic echo, rqt_plot and rosbag on our topics
  python3-sensor-msgs python3-geometry-msgs python3-visualization-msgs python3-tf2-msgs
  python3-diagnostic-msgs python3-std-srvs rosbash
  gnuplot-nox python3-yaml
)
# libtorch: 1.13 (CPU) on bookworm; 2.6 on trixie, CPU from main or CUDA from contrib.
if [ "$cuda" = 1 ]; then
  if [ "$codename" = bookworm ]; then
    echo "setup.sh: --cuda: Debian 12 has no CUDA libtorch; use Debian 13, or PyTorch's own" \
      "libtorch with a ROS-free build (README, 'On a GPU')" >&2
    exit 1
  fi
  PACKAGES+=(libtorch-cuda-dev)
else
  PACKAGES+=(libtorch-dev)
fi

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  if [ "$cuda" = 1 ] && ! apt-cache show libtorch-cuda-dev >/dev/null 2>&1; then
    echo "setup.sh: --cuda: libtorch-cuda-dev is in trixie's contrib (its CUDA libraries in" \
      "non-free): add 'contrib non-free' to the Components of /etc/apt/sources.list.d/debian.sources" >&2
    exit 1
  fi
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
echo "setup: all ${#PACKAGES[@]} packages present (Debian $codename$([ "$cuda" = 1 ] && echo ", CUDA libtorch"))"
