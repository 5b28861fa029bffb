#!/usr/bin/env bash
# Installs every Debian 12 package prospec needs. Non-interactive and idempotent;
# works as root or through sudo.
set -euo pipefail

PACKAGES=(
  build-essential cmake git pkg-config clang-format
  ros-base ros-core-dev libroscpp-dev catkin python3-roslaunch python3-rostest
  librostest-dev ros-message-generation libstd-msgs-dev libsensor-msgs-dev
  libvisualization-msgs-dev libgeometry-msgs-dev libstd-srvs-dev
  libtf2-dev libtf2-ros-dev libtf2-geometry-msgs-dev liburdfdom-dev
  ros-robot-state-publisher librobot-state-publisher-dev
  libmujoco-dev libqhull-dev libosmesa6-dev
  libtorch-dev libopenblas0-pthread libeigen3-dev
  libyaml-cpp-dev libcli11-dev
  colcon python3-colcon-ros python3-colcon-cmake
  libgtest-dev libbenchmark-dev catkin-lint
  rviz xvfb imagemagick xauth
  # python message modules, for rostopic echo, rqt_plot and rosbag on our topics
  python3-sensor-msgs python3-geometry-msgs python3-visualization-msgs python3-tf2-msgs
  gnuplot-nox python3-yaml
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi
echo "setup: all ${#PACKAGES[@]} packages present"
