#!/usr/bin/env bash
# Runs the benchmarks reported in docs/performance.md (sets up first; starts a ROS master on a
# free loopback port for the roscpp baselines and stops it afterwards).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="/usr/sbin:/usr/bin:/sbin:/bin:${PATH}"  # Debian's programs first (setup.sh says why)
"$root/scripts/setup.sh" >/dev/null
# shellcheck source=/dev/null
source "$root/env-star.sh" >/dev/null
# shellcheck source=/dev/null
source "$root/scripts/ros-master.sh"
"$root/build/bin/bench_kinematics" "$@"
"$root/build/bin/bench_collision" "$@"
"$root/build/bin/bench_planning" "$@"
"$root/build/bin/bench_topics" "$@"
"$root/build/bin/bench_ros_bridge" "$@"
"$root/build/bin/bench_webview" "$@"
