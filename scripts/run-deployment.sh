#!/usr/bin/env bash
# What run-main.sh and run-view.sh share: set up, then run one deployment with star-deploy.
#   run-deployment.sh DEPLOYMENT [star-deploy options...]   (DEPLOYMENT relative to the tree)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="/usr/sbin:/usr/bin:/sbin:/bin:${PATH}"  # Debian's programs first (setup.sh says why)
deployment="$1"
shift
"$root/scripts/setup.sh"
# shellcheck source=/dev/null
source "$root/env-star.sh"
exec "$root/build/bin/star-deploy" "$root/$deployment" "$@"
