#!/usr/bin/env bash
# Sets up, then runs every test: the function-length check, the full suite in build/ (with label
# install: build/ installed into a temporary prefix, the out-of-tree example built against it
# and run, the .deb checked),
# the framework tests and the framework's realtime (allocation) tests under ThreadSanitizer in
# build-tsan/, the component tests under AddressSanitizer in build-asan/, the mutation test of
# the driver's guards in build-mutation/, and each fuzz target under libFuzzer for a minute in
# build-fuzz/.
# Starts what the tests need (a ROS master on a free loopback port) and stops it afterwards.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="/usr/sbin:/usr/bin:/sbin:/bin:${PATH}"  # Debian's programs first (setup.sh says why)
"$root/scripts/setup.sh"
# shellcheck source=/dev/null
source "$root/env-star.sh" >/dev/null

status=0
run() {  # name, then the command; keeps going so that every suite reports
  echo "=== $1"
  shift
  if ! "$@"; then
    echo "=== FAILED: $*"
    status=1
  fi
}

# First, what needs no build: no C++ function outside test/ is longer than 60 lines.
run "no function longer than 60 lines (scripts/check-function-length.py)" \
  python3 "$root/scripts/check-function-length.py"

# The ROS tests (label ros) need a master: one on a free loopback port, stopped on exit
# whatever happens (the trap in ros-master.sh).
# shellcheck source=/dev/null
source "$root/scripts/ros-master.sh"

run "all tests (build/)" ctest --test-dir "$root/build" -j2 --output-on-failure --timeout 600
run "20 realtime runs of prob3_sim and of prob3_ros_sim under stress-ng --cpu 2" bash "$root/scripts/load-test.sh" 20
run "mutation test of the driver's guards (build-mutation/)" bash "$root/scripts/mutation-test.sh"

run "configure build-tsan" cmake -S "$root" -B "$root/build-tsan" -DSTAR_FRAMEWORK_ONLY=ON \
  -DSTAR_SANITIZE=thread -DCMAKE_BUILD_TYPE=RelWithDebInfo
run "build build-tsan" cmake --build "$root/build-tsan" -j2
run "framework and framework realtime tests under ThreadSanitizer (build-tsan/)" \
  env TSAN_OPTIONS="halt_on_error=1" STAR_PLUGIN_PATH="$root/build-tsan/lib" \
  ctest --test-dir "$root/build-tsan" -j2 -L "framework|realtime" --output-on-failure --timeout 600

run "configure build-asan" cmake -S "$root" -B "$root/build-asan" -DSTAR_SANITIZE=address \
  -DCMAKE_BUILD_TYPE=RelWithDebInfo
run "build build-asan" cmake --build "$root/build-asan" -j2 --target component_tests fault_tests \
  fuzz_cfg fuzz_urdf fuzz_kinematics fuzz_kinematics_cli
run "component tests, soak and fuzz replay under AddressSanitizer (build-asan/)" \
  env ASAN_OPTIONS="detect_leaks=1:halt_on_error=1" \
  LSAN_OPTIONS="suppressions=$root/test/fuzz/lsan.supp" \
  ctest --test-dir "$root/build-asan" -j2 -L "component|fuzz" --output-on-failure --timeout 900

run "fuzzing with libFuzzer (build-fuzz/, 60 s per target)" bash "$root/scripts/fuzz.sh" 60

# Last, once every build folder exists: everything they and the tests used from the system
# comes from a package that setup.sh names (or a dependency of one).
run "set-up covers every system file used (scripts/check-packages.py)" \
  python3 "$root/scripts/check-packages.py" "$root/build" "$root/build-tsan" "$root/build-asan" \
  "$root/build-fuzz"

if [ $status -eq 0 ]; then echo "=== all suites passed"; else echo "=== some suite FAILED"; fi
exit $status
