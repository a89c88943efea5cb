#!/usr/bin/env bash
# Makes docs/rviz.png, the picture in README.md and docs/rviz.md: scripts/rviz-view.sh with the
# shipped RViz config and the demo's goals, on a virtual display (xvfb-run), then a screenshot.
#   rviz-screenshot.sh [rviz-view.sh options]
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="/usr/sbin:/usr/bin:/sbin:/bin:${PATH}"
shot="$(mktemp /tmp/rviz-screenshot.XXXXXX.png)"
trap 'rm -f "$shot"' EXIT
xvfb-run -a -s "-screen 0 1280x900x24" bash "$root/scripts/rviz-view.sh" --screenshot "$shot" "$@"
# The RViz window only (the config puts it at 0,0, 1200 x 800), not the empty rest of the screen.
convert "$shot" -crop 1200x800+0+0 +repage "$root/docs/rviz.png"
echo "rviz-screenshot: docs/rviz.png ($(identify -format '%wx%h' "$root/docs/rviz.png"))"
