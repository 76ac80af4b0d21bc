#!/usr/bin/env bash
# One entry point for a fresh Debian 12 machine (run as root, or with sudo available):
#   bash scripts/setup.sh --demo   install what is missing, build (Release), run the main job
#   bash scripts/setup.sh --test   install what is missing, build (Release), run every test
# Build folder: build/ (LOOKOUT_BUILD_DIR overrides). Demo output: demo-out/.
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-}"
case "$mode" in
  --demo|--test|--build) ;;
  *) echo "usage: bash scripts/setup.sh --demo | --test | --build" >&2; exit 2 ;;
esac

packages=(
  build-essential cmake ninja-build pkg-config git
  libopencv-dev opencv-doc libeigen3-dev libtbb-dev
  libboost-program-options-dev libboost-iostreams-dev libboost-dev
  nlohmann-json3-dev libyaml-cpp-dev zlib1g-dev libbz2-dev liblz4-dev
  libgtest-dev libgmock-dev python3-numpy
  # ROS 1 (Debian 12 packages it): lookout_node (ros/) builds when these are found, and its
  # test runs roscore, rosbag play and a rospy recorder; the bag tests write bags with
  # Debian's rosbag. Without them everything else builds and tests (those tests skip).
  # rviz (to look at the node's topics) is left to the user: apt install rviz.
  libroscpp-dev libtf2-ros-dev libcv-bridge-dev libimage-transport-dev
  libsensor-msgs-dev libnav-msgs-dev libgeometry-msgs-dev libvisualization-msgs-dev libstd-msgs-dev
  python3-rosbag python3-roslaunch python3-rosparam python3-rospy
  python3-sensor-msgs python3-nav-msgs python3-tf2-msgs python3-geometry-msgs
  python3-visualization-msgs python3-std-msgs
)
. scripts/lib/ensure_packages.sh
ensure_packages setup "${packages[@]}"

build="${LOOKOUT_BUILD_DIR:-build}"
cmake -S . -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j "$(nproc)"

case "$mode" in
  --demo) "$build/tools/lookout" demo --out demo-out ;;
  --test) ctest --test-dir "$build" --output-on-failure -j "$(nproc)" ;;
  --build) ;;
esac
