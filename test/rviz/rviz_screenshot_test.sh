#!/usr/bin/env bash
# RViz as a user starts it (ctest runs this under xvfb-run, label rviz): scripts/rviz-view.sh
# with the shipped config, the demo's goals, then a screenshot; and the same with a copy of the
# config whose RobotModel display is off. Checks: RViz's log has no error or warning, no display
# is flagged in the Displays panel, the screenshot is not blank, and it differs from the one
# without the robot where the arm is.
#   rviz_screenshot_test.sh OUT_DIR
set -euo pipefail
out="$1"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
export PATH="/usr/sbin:/usr/bin:/sbin:/bin:${PATH}"
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAILED: $*" >&2; exit 1; }

# The same view without the robot: the RobotModel display disabled, nothing else changed.
python3 - "$root/cfg/rviz/prob3.rviz" "$out/no_robot.rviz" <<'EOF'
import sys
text = open(sys.argv[1]).read()
start = text.index("Class: rviz/RobotModel")
end = text.index("\n    - ", start)
block = text[start:end].replace("\n      Enabled: true", "\n      Enabled: false")
block = block.replace("\n      Value: true", "\n      Value: false")
assert block != text[start:end], "no RobotModel switch found in the shipped config"
open(sys.argv[2], "w").write(text[:start] + block + text[end:])
EOF

bash "$root/scripts/rviz-view.sh" --screenshot "$out/arm.png" --log-dir "$out/arm" ||
  fail "rviz-view.sh with the shipped config (logs in $out/arm)"
bash "$root/scripts/rviz-view.sh" --rviz-config "$out/no_robot.rviz" \
  --screenshot "$out/no_robot.png" --log-dir "$out/no_robot" ||
  fail "rviz-view.sh without the robot (logs in $out/no_robot)"

# Both runs stopped everything they started (rviz-view.sh lists it in started.pids).
for run in arm no_robot; do
  [ -s "$out/$run/started.pids" ] || fail "rviz-view.sh listed nothing it started ($run)"
  while read -r pid; do
    ! kill -0 "$pid" 2>/dev/null || fail "process $pid started by rviz-view.sh ($run) still runs"
  done <"$out/$run/started.pids"
done
echo "rviz-view.sh stopped the $(cat "$out"/*/started.pids | wc -l) processes it started"

# RViz logs a display it cannot create, a config it cannot read or a robot model it cannot parse
# as ERROR, WARN or FATAL lines. (rospack's "no such package media_export" is RViz looking for
# an optional OGRE media path that Debian does not package: not a ROS log line, not a display.)
if grep -nE "\[ *(ERROR|WARN|FATAL) *\]" "$out/arm/rviz.log"; then
  fail "RViz's log has errors or warnings (above; $out/arm/rviz.log)"
fi
echo "RViz's log: $(wc -l <"$out/arm/rviz.log") lines, no ERROR, WARN or FATAL"

# What RViz shows but does not log: a display whose status is a warning or an error has its name
# in orange or red in the Displays panel (the shipped config puts the window at 0,0 and the
# names in this column); an OK display's name is blue or black.
flagged="$(convert "$out/arm.png" -crop 126x170+44+85 +repage txt:- |
  awk -F'[(),]' 'NR > 1 && $3 > 150 && $5 < 100 && $3 - $4 > 40 { n++ } END { print n + 0 }')"
echo "Displays panel: $flagged orange or red pixels in the display names"
[ "$flagged" -eq 0 ] || fail "a display of the shipped config reports a warning or an error"

stddev="$(convert "$out/arm.png" -colorspace gray -format '%[fx:standard_deviation]' info:)"
echo "screenshot: grey standard deviation $stddev"
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) > 0.05 else 1)" "$stddev" ||
  fail "the screenshot is blank (standard deviation $stddev)"

# Pixels that differ by more than 10 % between the two: the arm (about 3 % of the screen).
differing="$(compare -metric AE -fuzz 10% "$out/arm.png" "$out/no_robot.png" null: 2>&1 || true)"
total="$(identify -format '%[fx:w*h]' "$out/arm.png")"
echo "with and without the robot: $differing of $total pixels differ"
python3 -c "import sys; sys.exit(0 if float(sys.argv[1]) > 0.01 * float(sys.argv[2]) else 1)" \
  "$differing" "$total" || fail "the screenshot does not show the arm ($differing pixels differ)"
echo "PASSED"
