#!/bin/bash
# Runs a DDS test confined to this machine: in a network namespace of its own whose only
# interface is loopback (brought up here), with Cyclone DDS on loopback only and no multicast
# (cfg/dds/cyclonedds-localhost.xml). Discovery traffic cannot leave the machine: the namespace
# has no other interface. The test checks both itself (test_dds.cpp, Confinement.*).
#   run-confined.sh PROGRAM [ARGS...]
set -euo pipefail
here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
if [ -z "${STAR_DDS_CONFINED:-}" ]; then
  # The namespace left behind, for the test to check that it is not the one it runs in.
  outer="$(readlink /proc/self/ns/net)"
  exec unshare --net -- env STAR_DDS_CONFINED=1 STAR_DDS_OUTER_NETNS="$outer" "$0" "$@"
fi
ip link set lo up
export CYCLONEDDS_URI="file://$here/../../cfg/dds/cyclonedds-localhost.xml"
exec "$@"
