#!/usr/bin/env bash
# Installs the Debian 12 packages STAR needs (only those missing; apt-get update only then),
# then configures and builds everything in build/ with -j2.
#   setup.sh                   install what is missing, build
#   setup.sh --list-packages   print the package list, one a line (scripts/check-packages.py
#                              reads it: this list is the only place the names are written)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# Debian's own programs first: a machine image may put its own python3 (pyenv) or node ahead
# of them on PATH, and what runs here must be what a fresh Debian 12 machine has.
export PATH="/usr/sbin:/usr/bin:/sbin:/bin:${PATH}"

packages=(
  build-essential cmake pkg-config git
  ccache   # the build folders and clones on one machine share compiled objects
  libgtest-dev libgmock-dev libbenchmark-dev   # tests and benchmarks
  libtinyxml2-dev libspdlog-dev libcli11-dev nlohmann-json3-dev   # cfg, logging, CLIs, JSON
  libexpected-dev   # tl::expected: Expected<T>, a value or the Status why not (checked access)
  liborocos-kdl-dev libkdl-parser-dev liburdfdom-dev liburdfdom-headers-dev liburdfdom-tools
  libeigen3-dev
  libfcl-dev   # collision checking (fcl_collision plugin): FCL, the library MoveIt uses
  libroscpp-dev libstd-msgs-dev libgeometry-msgs-dev python3-rosmaster   # roscpp, a real master
  libsensor-msgs-dev libtrajectory-msgs-dev   # the ROS transport's standard types
  python3-rosbag   # rosbag record / read, run by a ROS test
  rviz ros-robot-state-publisher   # the RViz view (scripts/rviz-view.sh) and its TF
  libnav-msgs-dev libvisualization-msgs-dev   # the ROS transport's Path and MarkerArray
  libtf2-ros-dev   # the rviz test reads robot_state_publisher's TF with a tf2 listener
  xvfb xauth imagemagick   # the rviz test: RViz on a virtual display (xvfb-run), a screenshot
  python3-gencpp python3-genmsg ros-geometry-msgs ros-std-msgs   # ROS message generation
  ros-trajectory-msgs   # planned_trajectory's .msg embeds trajectory_msgs/JointTrajectory
  libcpp-httplib-dev   # the web view's HTTP server (Components/WebView)
  nodejs npm   # the web view's page libraries (npm ci) and its browser tests
  chromium   # the browser the web view's tests drive (headless, software WebGL)
  clang libclang-rt-14-dev   # libFuzzer for the fuzz targets (scripts/fuzz.sh)
  stress-ng   # CPU load for the realtime runs of scripts/load-test.sh (late driver cycles)
  dpkg-dev file   # the .deb (cpack -G DEB): dpkg-shlibdeps finds its runtime dependencies, file its ELF files
  libompl-dev   # motion planning around obstacles (RRTConnect and the path simplifier)
  cyclonedds-dev cyclonedds-tools   # the DDS transport (ROS 2 on the wire) and idlc for its types
  libfastrtps-dev fastddsgen   # a second DDS implementation: the interoperability test's peer
  iproute2   # `ip link set lo up` in the DDS tests' own network namespace (test/dds/run-confined.sh)
  apt python3   # setup itself and the helper scripts (scripts/check-packages.py)
)
if [ "${1:-}" = "--list-packages" ]; then
  printf '%s\n' "${packages[@]}"
  exit 0
fi

# A name counts as present when that package is installed, or when an installed package
# Provides it. Explicitly so, for one known case: a machine image may carry NodeSource's nodejs,
# which Provides (and Conflicts with) Debian's npm; installing Debian's npm there would fail or
# replace the image's Node.js. scripts/check-packages.py applies the same rule.
provided="$(dpkg-query -W -f='${db:Status-Abbrev}|${Provides}\n' 2>/dev/null |
  sed -n 's/^ii *|//p' | tr ',' '\n' | sed -E 's/^ *([^ ]+).*/\1/')"
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" && continue
  grep -qx -- "$p" <<<"$provided" && { echo "setup: $p is provided by an installed package"; continue; }
  missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  if [ "$(id -u)" -ne 0 ]; then sudo=sudo; else sudo=; fi
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all ${#packages[@]} packages present"
fi

cmake -S "$root" -B "$root/build" -DCMAKE_BUILD_TYPE=Release >/dev/null
# The web view's page libraries and the browser tests' driver, exactly as the committed lock
# file pins them, into the build folder (never into the sources); again only when the lock
# changed, so that a set-up without changes asks no registry.
web="$root/build/web"
lock="$root/Components/WebView/package-lock.json"
if ! cmp -s "$lock" "$web/package-lock.json" || [ ! -d "$web/node_modules" ]; then
  mkdir -p "$web"
  cp "$root/Components/WebView/package.json" "$lock" "$web/"
  echo "setup: npm ci in $web"
  (cd "$web" && npm ci --no-audit --no-fund --loglevel=error)
fi
cmake --build "$root/build" -j2
