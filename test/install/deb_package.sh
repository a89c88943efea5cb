#!/usr/bin/env bash
# The Debian package of the installation, built with CPack from build/ and checked, never
# installed (an installed copy would shadow the tree's headers in later builds): its control
# fields, its files, and that apt could install it on this machine (apt-get install -s).
#   deb_package.sh BUILD_DIR VERSION
set -euo pipefail
build="$(cd "$1" && pwd)"
version="$2"
tmp="$(mktemp -d "${TMPDIR:-/tmp}/star-deb.XXXXXX")"
trap 'rm -rf "$tmp"' EXIT
fail() {
  echo "FAIL: $*"
  exit 1
}

(cd "$tmp" && cpack -G DEB --config "$build/CPackConfig.cmake" -B "$tmp" >"$tmp/cpack.log" 2>&1) ||
  { cat "$tmp/cpack.log"; fail "cpack"; }
debs=("$tmp"/star_*.deb)
[ -f "${debs[0]}" ] || { cat "$tmp/cpack.log"; fail "cpack made no star_*.deb"; }
deb="${debs[0]}"

dpkg-deb -I "$deb" >"$tmp/info"
grep -qx " Package: star" "$tmp/info" || fail "no Package: star"
grep -qx " Version: $version" "$tmp/info" || fail "not version $version"
depends="$(sed -n 's/^ Depends: //p' "$tmp/info")"
names="$(sed 's/, /\n/g' <<<"$depends" | sed 's/ .*//')"  # one package name a line
depends_on() { grep -qxF -- "$1" <<<"$names"; }
# From dpkg-shlibdeps: the package of every system library the programs and libraries link.
owner() {  # a library's path as ldd prints it (/lib may stand for /usr/lib)
  { dpkg -S "$1" 2>/dev/null || dpkg -S "/usr$1"; } | sed -n '1s/:.*//p'
}
for bin in "$build/bin/star-deploy" "$build/bin/myp-sim-node" "$build/lib/libstar_kdl_chain.so" \
  "$build/lib/libstar_planning.so" "$build/lib/libfcl_collision.so" "$build/lib/libompl_planning.so"; do
  for needed in $(readelf -d "$bin" | sed -n 's/.*Shared library: \[\(.*\)\]/\1/p'); do
    case "$needed" in libstar_*) continue ;; esac
    lib="$(ldd "$bin" | sed -n "s|^[[:space:]]*$needed => \(/[^ ]*\) .*|\1|p")"
    p="$(owner "$lib")"
    # The package itself, or a name it provides (libspdlog1.10 is depended on as -fmt9).
    found=
    for n in "$p" $(dpkg-query -W -f='${Provides}' "$p" | sed -E 's/ \([^)]*\)//g; s/,/ /g'); do
      depends_on "$n" && found=1
    done
    [ -n "$found" ] || fail "Depends lacks $p ($lib, loaded by $bin): $depends"
  done
done
# Declared by hand: what the headers and the CMake package need.
for p in libspdlog-dev nlohmann-json3-dev libexpected-dev liborocos-kdl-dev libeigen3-dev liburdfdom-dev pkg-config; do
  depends_on "$p" || fail "Depends lacks $p: $depends"
done
depends_on libtinyxml2-dev && fail "Depends names libtinyxml2-dev, which no installed header needs: $depends"

# "MODE OWNER SIZE DATE TIME PATH[ -> TARGET]" per entry
dpkg-deb -c "$deb" | sed -E 's/^([^ ]+ +){5}//; s/ -> .*//' >"$tmp/files"
for f in ./usr/bin/star-deploy ./usr/bin/star-kinematics ./usr/bin/myp-sim-node \
  ./usr/lib/libstar_framework.so ./usr/lib/libstar_interfaces.so ./usr/lib/libstar_kdl_chain.so \
  ./usr/lib/libstar_planning.so ./usr/lib/libstar_trajectory.so ./usr/lib/libstar_probes.so \
  ./usr/lib/star/libarm_driver.so ./usr/lib/star/libtool_input.so ./usr/lib/star/libarm_prob3_kinematics.so \
  ./usr/lib/star/libfcl_collision.so ./usr/lib/star/libstar_transport_ros.so \
  ./usr/lib/star/libstar_transport_dds.so ./usr/share/star/cfg/dds/cyclonedds-localhost.xml \
  ./usr/lib/star/libompl_planning.so ./usr/share/star/cfg/plugins/ompl_planning.xml \
  ./usr/include/star/MotionPlanningInterface.hpp ./usr/include/star/planning/JointPath.hpp \
  ./usr/include/star/Component.hpp ./usr/include/star/ArmKinematicsInterface.hpp \
  ./usr/include/star/planning/LinePlanner.hpp ./usr/lib/cmake/star/starConfig.cmake \
  ./usr/lib/cmake/star/starTargets.cmake ./usr/share/star/env-star.sh \
  ./usr/share/star/cfg/ArmDriver.xml ./usr/share/star/urdf/prob3.urdf; do
  grep -qx -- "$f" "$tmp/files" || fail "the package lacks $f"
done

apt-get install -s "$deb" >"$tmp/apt" 2>&1 || { cat "$tmp/apt"; fail "apt-get install -s"; }
grep -q "^Inst star " "$tmp/apt" || { cat "$tmp/apt"; fail "apt would not install star"; }
echo "$(basename "$deb"): $(wc -l <"$tmp/files") entries; Depends: $depends"
