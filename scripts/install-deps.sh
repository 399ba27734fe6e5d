#!/usr/bin/env bash
# Installs pgcd-mc's build and test dependencies from Debian's packages.
# Idempotent: packages already present are left alone. Needs root (or sudo).
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config
  libeigen3-dev libtbb-dev libboost-dev libboost-program-options-dev
  libceres-dev libcgal-dev libgmp-dev libmpfr-dev libmpfi-dev libz3-dev
  libbenchmark-dev libgtest-dev libgmock-dev
  nlohmann-json3-dev
  clang libclang-rt-14-dev
  spin
  # pgcd-run's ROS 1 backend (Debian's ROS 1 packages; rosbag's headers reach into pluginlib's ROS 2 side)
  libroscpp-dev libtf2-ros-dev libtf2-msgs-dev libtf2-geometry-msgs-dev librosbag-dev
  libsensor-msgs-dev libgeometry-msgs-dev libstd-msgs-dev python3-rosmaster
  librcpputils-dev librcutils-dev libament-index-cpp-dev
)

missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done

if [ "${#missing[@]}" -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
echo "install-deps: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
