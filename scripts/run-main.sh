#!/usr/bin/env bash
# The main job: set up, then move the simulated P-Rob 3's tool along a straight line.
# Extra arguments go to star-deploy (e.g. --clock simulated, --set ToolInput.ToolEnd="...").
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/setup.sh"
# shellcheck source=/dev/null
source "$root/env-star.sh"
exec "$root/build/bin/star-deploy" "$root/cfg/deployments/prob3_sim.xml" "$@"
