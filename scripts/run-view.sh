#!/usr/bin/env bash
# The web view: set up, then run the simulated P-Rob 3 with the view until Ctrl-C; open the URL
# it prints (http://127.0.0.1:8080/?token=...). Extra arguments go to star-deploy, e.g.
# --set WebView.Port=0 (any free port) or --set WebView.TokenFile=$HOME/.star-token.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="/usr/sbin:/usr/bin:/sbin:/bin:${PATH}"  # Debian's programs first (setup.sh says why)
"$root/scripts/setup.sh"
# shellcheck source=/dev/null
source "$root/env-star.sh"
exec "$root/build/bin/star-deploy" "$root/cfg/deployments/prob3_sim_view.xml" "$@"
