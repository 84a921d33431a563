#!/usr/bin/env bash
# One command from a fresh Debian 12 machine to a built and checked rgbd_people.
#
#   scripts/setup.sh demo    install what is missing, build (Release), run `rgbd-people demo`
#   scripts/setup.sh test    install what is missing, build (Release), run every test through CTest
#   scripts/setup.sh build   install what is missing and build
#
# Idempotent and quiet when everything is already there. Needs root (or sudo) only to install packages.
# Environment: BUILD_DIR (default build), BUILD_TYPE (default Release; Asan for the sanitizer build),
# JOBS (default: number of cores).
set -euo pipefail
cd "$(dirname "$0")/.."
action=${1:-build}
case "$action" in demo|test|build) ;; *) echo "usage: scripts/setup.sh demo|test|build" >&2; exit 2 ;; esac

# Debian 12 packages the build and the tests need (docs/architecture.md says what each is for).
packages=(
  cmake g++ make pkg-config
  libeigen3-dev libopencv-dev opencv-data libpcl-dev libyaml-cpp-dev nlohmann-json3-dev libcli11-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev
  # ROS 1 (docs/ros.md): the nodes, nodelets, bags and the tests' rosmaster; iproute2 for the
  # tests' emulated hosts (network namespaces).
  ros-core-dev librosbag-dev libtf2-ros-dev libmessage-filters-dev libsensor-msgs-dev libnav-msgs-dev
  libvisualization-msgs-dev libtf2-msgs-dev libnodeletlib-dev libnodelet-dev libbondcpp-dev libnodeletlib-tools
  ros-message-generation python3-rosmaster python3-roslaunch iproute2
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  echo "setup: installing ${#missing[@]} Debian package(s): ${missing[*]}"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi

build_dir=${BUILD_DIR:-build}
build_type=${BUILD_TYPE:-Release}
jobs=${JOBS:-$(nproc)}
mkdir -p "$build_dir"
if ! cmake -S . -B "$build_dir" -DCMAKE_BUILD_TYPE="$build_type" >"$build_dir/configure.log" 2>&1; then
  cat "$build_dir/configure.log"; exit 1
fi
echo "setup: building ($build_type) in $build_dir with $jobs job(s)"
if ! cmake --build "$build_dir" -j "$jobs" >"$build_dir/build.log" 2>&1; then
  grep -E "error|Error" -A3 "$build_dir/build.log" | head -60; echo "setup: build failed, see $build_dir/build.log"; exit 1
fi

case "$action" in
  demo) exec "$build_dir/rgbd-people" demo ;;
  test) exec ctest --test-dir "$build_dir" --output-on-failure -j "$jobs" ;;
  build) echo "setup: built $build_dir/rgbd-people" ;;
esac
