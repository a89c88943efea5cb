#!/usr/bin/env bash
# Copies the web view's pictures that the browser tests made into docs/, where README.md and
# docs/webview.md show them: webview.png (web.motion: a plan executed, its line on show) and
# webview-phone.png (web.layout: the page on a 390 x 844 phone with a plan shown), webview-plan.png
# (web.motion: a plan before Execute, its joint velocities and accelerations plotted). The tests
# write only into the build folder.
#   bash scripts/update-screenshot.sh [BUILD_DIR]     after: ctest --test-dir build -R 'web\.(motion|layout)'
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build}"
for name in webview.png webview-phone.png webview-plan.png; do
  shot="$build/web/test-output/$name"
  if [ ! -f "$shot" ]; then
    echo "update-screenshot: no $shot: run ctest --test-dir $build -R 'web\.(motion|layout)' first" >&2
    exit 1
  fi
done
for name in webview.png webview-phone.png webview-plan.png; do
  cp "$build/web/test-output/$name" "$root/docs/$name"
  echo "update-screenshot: docs/$name from $build/web/test-output/$name"
done
