#!/usr/bin/env bash
# Realtime runs under CPU load: `stress-ng --cpu 2` keeps both cores busy while prob3_sim (one
# process, simulated arm) and prob3_ros_sim (the ROS bridge against myp-sim-node) each run
# RUNS times (default 20) on the realtime clock. Every run must reach its goal: late driver
# cycles hold the trajectory's time base instead of making the setpoints jump (issue 11).
# Each run must exit 0 with the result line last on stdout, "result":"done".
#   scripts/load-test.sh [RUNS]
# Needs a build in build/ and stress-ng (scripts/setup.sh installs both). Uses the ROS master
# of ROS_MASTER_URI if one answers there, else starts one (scripts/ros-master.sh).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
runs="${1:-20}"
# shellcheck source=/dev/null
source "$root/env-star.sh" >/dev/null
deploy="$root/build/bin/star-deploy"
work="$(mktemp -d)"

master_answers() {
  [ -n "${ROS_MASTER_URI:-}" ] && python3 -c "import xmlrpc.client,sys; \
xmlrpc.client.ServerProxy('${ROS_MASTER_URI}').getPid('/load_test')" >/dev/null 2>&1
}
if ! master_answers; then
  # shellcheck source=/dev/null
  source "$root/scripts/ros-master.sh"
fi

pids=()
cleanup() {
  local rc=$?
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null || true; done
  for p in "${pids[@]}"; do wait "$p" 2>/dev/null || true; done
  if [ -n "${STAR_ROSMASTER_PID:-}" ]; then
    kill "$STAR_ROSMASTER_PID" 2>/dev/null || true
    wait "$STAR_ROSMASTER_PID" 2>/dev/null || true
  fi
  rm -rf "$work"
  exit "$rc"
}
trap cleanup EXIT

stress-ng --cpu 2 --timeout 600s --quiet &
pids+=($!)
ns="/load_test_$$"
"$root/build/bin/myp-sim-node" "__name:=load_test_node_$$" "_namespace:=$ns" >"$work/node.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do grep -q serving "$work/node.log" && break; sleep 0.1; done

# Two short lines (about 6 cm) from the ready pose and back, so that every run moves, also on
# myp-sim-node, whose arm stays where the previous run left it.
goals=("0.36 0.05 0.23 3.14159265 0 3.14159265" "0.395 0 0.214 3.14159265 0 3.14159265")

failed=0
run_series() {  # name, deployment, extra star-deploy arguments...
  local name=$1 deployment=$2
  shift 2
  local reached=0 late=0
  for i in $(seq "$runs"); do
    local goal="${goals[$(((i - 1) % 2))]}"
    local rc=0
    "$deploy" "$root/cfg/deployments/$deployment" --set "ToolInput.ToolEnd=$goal" "$@" \
      >"$work/out" 2>"$work/err" || rc=$?
    local verdict
    verdict="$(python3 - "$work/out" "$rc" <<'EOF'
import json, sys
lines = open(sys.argv[1]).read().splitlines()
try:
    r = json.loads(lines[-1])
except (IndexError, ValueError):
    print("no-result-line 0"); sys.exit()
ok = sys.argv[2] == "0" and r.get("result") == "done" and r.get("goal_reached") is True
print(("ok" if ok else "FAILED:" + r.get("result", "?") + ":" + r.get("reason", "?").replace(" ", "_")[:200]),
      r.get("late_cycles", 0))
EOF
)"
    late=$((late + ${verdict##* }))
    if [ "${verdict%% *}" = ok ]; then
      reached=$((reached + 1))
    else
      echo "load-test: $name run $i (exit $rc): ${verdict%% *}"
      tail -5 "$work/err"
    fi
  done
  echo "load-test: $name: $reached of $runs realtime runs reached their goal under stress-ng --cpu 2 ($late late driver cycles in all, each held)"
  [ "$reached" -eq "$runs" ] || failed=1
}

run_series prob3_sim prob3_sim.xml
run_series prob3_ros_sim prob3_ros_sim.xml --set "ArmDriver.ArmInterface.Namespace=$ns"
exit $failed
