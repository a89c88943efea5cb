#!/usr/bin/env bash
# The main job: set up, then move the simulated P-Rob 3's tool along a straight line.
# Extra arguments go to star-deploy (e.g. --clock simulated, --set ToolInput.ToolEnd="...").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="/usr/sbin:/usr/bin:/sbin:/bin:${PATH}"  # Debian's programs first (setup.sh says why)
"$root/scripts/setup.sh"
# shellcheck source=/dev/null
source "$root/env-star.sh"
exec "$root/build/bin/star-deploy" "$root/cfg/deployments/prob3_sim.xml" "$@"
