#!/usr/bin/env bash
# scripts/check-packages.py must fail, and name the package, when setup.sh's list lacks a
# package the build needs. Each case removes one name from a copy of setup.sh (the list's only
# source) and runs the check over the build folder with that copy.
#   check_catches_missing_package.sh SOURCE_DIR BUILD_DIR
set -uo pipefail
src="$1" build="$2"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT
status=0
# package to remove, then what must be used from it: a header the ROS transport reads (the bug
# this check was written for), a library every component links, a program a test runs.
for case in "libsensor-msgs-dev:sensor_msgs/" "libspdlog-dev:spdlog" "python3-rosmaster:rosmaster"; do
  pkg="${case%%:*}" evidence="${case#*:}"
  sed -E "s/(^|[[:space:]])${pkg}([[:space:]]|$)/\1\2/" "$src/scripts/setup.sh" >"$tmp/setup.sh"
  if bash "$tmp/setup.sh" --list-packages | grep -qx -- "$pkg"; then
    echo "FAIL: could not remove $pkg from the copy of setup.sh"
    status=1
    continue
  fi
  out="$(python3 "$src/scripts/check-packages.py" --setup "$tmp/setup.sh" "$build" 2>&1)"
  rc=$?
  line="$(grep -E "NOT IN SETUP: ([^ ]+, )*${pkg}[ ,]" <<<"$out" -A1)"
  if [ $rc -ne 1 ] || [ -z "$line" ] || ! grep -q -- "$evidence" <<<"$line"; then
    echo "FAIL: without $pkg the check exited $rc and did not name it with a file of '$evidence':"
    echo "$out" | tail -20
    status=1
  else
    echo "ok: without $pkg: $(tr -s ' \n' ' ' <<<"$line")"
  fi
done
exit $status
