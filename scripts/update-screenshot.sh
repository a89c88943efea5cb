#!/usr/bin/env bash
# Copies the web view's picture that the browser test made (web.motion: a plan executed) into
# docs/, where README.md and docs/webview.md show it. The test writes only into the build folder.
#   bash scripts/update-screenshot.sh     after: ctest --test-dir build -R web.motion
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
shot="$root/build/web/test-output/webview.png"
if [ ! -f "$shot" ]; then
  echo "update-screenshot: no $shot: run ctest --test-dir build -R web.motion first" >&2
  exit 1
fi
cp "$shot" "$root/docs/webview.png"
echo "update-screenshot: docs/webview.png from $shot"
