#!/usr/bin/env bash
# The installed STAR as the author of another repository meets it: build/ installed into a
# temporary prefix, examples/my_star_project copied out of the tree and built against that
# prefix alone, and its deployment run (the example's kinematics plugin swapped into the driver
# by cfg, its component watching the joints) in an environment that has nothing of the tree.
#   example_against_prefix.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build="$(cd "$1" && pwd)"
src="$(cd "$2" && pwd)"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/star-install.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
prefix="$tmp/prefix"
fail() {
  echo "FAIL: $*"
  exit 1
}

# Over an older install: a header the framework no longer has must not survive.
mkdir -p "$prefix/include/star"
echo '#error "a header of an older install"' >"$prefix/include/star/Removed.hpp"
cmake --install "$build" --prefix "$prefix" >"$tmp/install.log"
[ ! -e "$prefix/include/star/Removed.hpp" ] && [ -f "$prefix/include/star/Status.hpp" ] ||
  fail "an install over an older one kept its header include/star/Removed.hpp"
# Installed files find each other relative to their place: none names the tree.
grep -rlF -e "$src" -e "$build" "$prefix/lib/cmake" "$prefix/share" && fail "the files above name the tree"
# tinyxml2 is the framework's own business: no installed header names it (a user needs no
# libtinyxml2-dev to build against the framework).
grep -rlw tinyxml2 "$prefix/include" && fail "the installed headers above name tinyxml2"
for f in "$prefix"/bin/* "$prefix"/lib/*.so "$prefix"/lib/star/*.so; do
  readelf -d "$f" | grep -E 'R(UN)?PATH' | grep -qF -e "$src" -e "$build" && fail "$f: RUNPATH names the tree"
done

# The user's repository lives elsewhere; a clean environment (no CPATH, no STAR_* of the tree).
cp -r "$src/examples/my_star_project" "$tmp/"
project="$tmp/my_star_project"
clean=(env -i PATH=/usr/bin:/bin HOME="${HOME:-$tmp}" LANG=C.UTF-8)
launcher=()
if command -v ccache >/dev/null; then
  launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
  clean+=(CCACHE_BASEDIR="$tmp")
fi
"${clean[@]}" cmake -S "$project" -B "$tmp/build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_FLAGS="-Wall -Wextra -Werror" "${launcher[@]}" \
  >"$tmp/configure.log" || { cat "$tmp/configure.log"; fail "configuring the example"; }
"${clean[@]}" cmake --build "$tmp/build" -j2 >"$tmp/build.log" 2>&1 ||
  { cat "$tmp/build.log"; fail "building the example"; }
# Every STAR header the compiler read came from the prefix (an installed copy in /usr/include
# or a path into the tree would show here).
# (Paths in them are relative to the build folder where ccache's base folder made them so.)
headers="$(find "$tmp/build" -name '*.o.d' -exec cat {} + | tr ' \\' '\n\n' | grep '/star/' |
  (cd "$tmp/build" && xargs realpath -m) | sort -u)"
[ -n "$headers" ] || fail "no STAR header in the example's dependency files"
outside="$(grep -v "^$prefix/include/star/" <<<"$headers" | grep -v "^$project/" || true)"
[ -z "$outside" ] || fail "headers read from outside the prefix: $outside"

# A plugin that calls into libstar_interfaces without linking star::interfaces fails when it is
# linked, not later in star-deploy's dlopen with "undefined symbol" (issue 16, item 2).
mkdir -p "$tmp/unlinked"
cat >"$tmp/unlinked/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.16)
project(unlinked LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(star REQUIRED)
add_library(unlinked MODULE unlinked.cpp)
target_link_libraries(unlinked PRIVATE star::framework)
CMAKE
cat >"$tmp/unlinked/unlinked.cpp" <<'CPP'
#include "star/Transform3D.hpp"
star::Transform3D twice(const star::Transform3D& t) { return t * t; }
CPP
"${clean[@]}" cmake -S "$tmp/unlinked" -B "$tmp/unlinked/build" -DCMAKE_PREFIX_PATH="$prefix" \
  "${launcher[@]}" >"$tmp/unlinked.log" 2>&1 || { cat "$tmp/unlinked.log"; fail "configuring the unlinked plugin"; }
if "${clean[@]}" cmake --build "$tmp/unlinked/build" >>"$tmp/unlinked.log" 2>&1; then
  fail "a plugin using star::Transform3D without star::interfaces linked"
fi
grep -q "undefined reference to .star::Transform3D::operator\*" "$tmp/unlinked.log" ||
  { cat "$tmp/unlinked.log"; fail "the unlinked plugin failed, but not for star::Transform3D"; }

# Both env-star.sh put their folders in front and keep the user's behind them.
paths() {  # ENV_STAR_SH: STAR_PLUGIN_PATH|STAR_CFG_PATH|LD_LIBRARY_PATH after sourcing it
  "${clean[@]}" STAR_PLUGIN_PATH=/own/lib STAR_CFG_PATH=/own/cfg LD_LIBRARY_PATH=/own/lib \
    STAR_BUILD="$build" bash -c \
    'source "$0" >/dev/null && echo "$STAR_PLUGIN_PATH|$STAR_CFG_PATH|$LD_LIBRARY_PATH"' "$1"
}
want="$prefix/lib/star:/own/lib|$prefix/share/star/cfg:$prefix/share/star/urdf:/own/cfg|$prefix/lib:/own/lib"
[ "$(paths "$prefix/share/star/env-star.sh")" = "$want" ] ||
  fail "installed env-star.sh: $(paths "$prefix/share/star/env-star.sh"), not $want"
want="$build/lib:/own/lib|$src/cfg:$src/urdf:/own/cfg|$build/lib:/own/lib"
[ "$(paths "$src/env-star.sh")" = "$want" ] || fail "env-star.sh: $(paths "$src/env-star.sh"), not $want"

deploy() {  # star-deploy ARGS... with the installed env-star.sh on top of the project's folders
  "${clean[@]}" STAR_PLUGIN_PATH="$tmp/build/lib" bash -c \
    'source "$0/share/star/env-star.sh" >/dev/null && cd "$1" && shift && star-deploy "$@"' \
    "$prefix" "$project" cfg/deployments/prob3_sim_mine.xml --clock simulated "$@"
}
field() {  # FILE KEY: a field of the result line (the last line of stdout)
  tail -n 1 "$1" | python3 -c "import json,sys; print(json.load(sys.stdin)['$2'])"
}

code=0
deploy >"$tmp/out" 2>"$tmp/err" || code=$?
[ "$code" -eq 0 ] || { cat "$tmp/err" "$tmp/out"; fail "the deployment exited $code"; }
[ "$(field "$tmp/out" result)" = done ] || fail "result $(tail -n 1 "$tmp/out")"
grep -q "\[ArmDriver.Kinematics\] Levenberg-Marquardt IK on 6 joints" "$tmp/err" || { cat "$tmp/err"; fail "my_kinematics was not the driver's kinematics"; }
seen="$(field "$tmp/out" joint_states_seen)"
peak="$(field "$tmp/out" peak_joint_speed_rad_s)"
python3 -c "import sys; sys.exit(not ($seen > 10 and 0 < $peak < 1.5))" ||
  fail "JointSpeedWatch saw $seen joint states, peak $peak rad/s"
echo "prob3_sim_mine: done, goal reached with my_kinematics; JointSpeedWatch saw $seen states, peak $peak rad/s"

# The component ends the run when a joint is too fast.
code=0
deploy --set JointSpeedWatch.WatchActivity.MaxJointSpeed=0.05 >"$tmp/out" 2>"$tmp/err" || code=$?
[ "$code" -eq 1 ] || { cat "$tmp/err" "$tmp/out"; fail "with MaxJointSpeed=0.05 the deployment exited $code, not 1"; }
[ "$(field "$tmp/out" result)" = failed ] || fail "result $(tail -n 1 "$tmp/out")"
field "$tmp/out" reason | grep -q "above MaxJointSpeed 0.05" || fail "reason: $(field "$tmp/out" reason)"
echo "prob3_sim_mine with MaxJointSpeed=0.05: failed, $(field "$tmp/out" reason)"
