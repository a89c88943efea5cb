#!/usr/bin/env bash
# The P-Rob 3 in RViz (docs/rviz.md): starts a ROS master if none answers, the view deployment
# (cfg/deployments/prob3_rviz.xml: the simulated driver and TcpView), robot_state_publisher and
# RViz with cfg/rviz/prob3.rviz, then sends the demo goals (the tool along straight lines);
# stops everything it started when RViz is closed, or on Ctrl-C.
#   rviz-view.sh [options] [-- star-deploy options for the view deployment]
#     --master URI          the master to use; started there if it does not answer
#                           (default: ROS_MASTER_URI if one answers, else a new one on a free
#                           loopback port)
#     --goals "POSES"       the demo's goals, ToolInput's ToolEnd format ("x y z r p y; ...")
#     --no-demo             send no goals (send your own with prob3_ros_input.xml)
#     --rviz-config FILE    another RViz config (default cfg/rviz/prob3.rviz)
#     --screenshot FILE     after the demo, take a PNG of the display (needs DISPLAY, e.g.
#                           under xvfb-run) and stop
#     --log-dir DIR         where the logs go (default: a new temporary folder)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export PATH="/usr/sbin:/usr/bin:/sbin:/bin:${PATH}"  # Debian's programs first (setup.sh says why)

master="" demo=1 screenshot="" logdir="" rviz_config="$root/cfg/rviz/prob3.rviz"
goals="0.30 0.20 0.25 3.14159265 0 3.14159265; 0.40 -0.15 0.30 3.14159265 0 3.14159265"
deploy_args=()
while (($#)); do
  case "$1" in
    --master) master="$2"; shift 2 ;;
    --goals) goals="$2"; shift 2 ;;
    --no-demo) demo=0; shift ;;
    --rviz-config) rviz_config="$2"; shift 2 ;;
    --screenshot) screenshot="$2"; shift 2 ;;
    --log-dir) logdir="$2"; shift 2 ;;
    --) shift; deploy_args=("$@"); break ;;
    -h|--help) sed -n '2,17p' "${BASH_SOURCE[0]}"; exit 0 ;;
    *) echo "rviz-view: unknown option '$1' (--help lists them)" >&2; exit 2 ;;
  esac
done
[ -f "$rviz_config" ] || { echo "rviz-view: no RViz config at $rviz_config" >&2; exit 2; }
[ -n "$screenshot" ] && [ -z "${DISPLAY:-}" ] &&
  { echo "rviz-view: --screenshot needs a display (DISPLAY is not set; try xvfb-run)" >&2; exit 2; }
logdir="${logdir:-$(mktemp -d /tmp/rviz-view.XXXXXX)}"
mkdir -p "$logdir"
rm -f "$logdir/started.pids"
# shellcheck source=/dev/null
source "$root/env-star.sh" >/dev/null
[ -x "$STAR_ROOT/build/bin/star-deploy" ] && [ -f "$STAR_ROOT/build/lib/libtcp_view.so" ] ||
  { echo "rviz-view: build first (bash scripts/setup.sh)" >&2; exit 2; }

answers() {  # the master at $1 answers
  python3 -c "import xmlrpc.client,sys; xmlrpc.client.ServerProxy(sys.argv[1]).getPid('/rviz_view')" \
    "$1" >/dev/null 2>&1
}
wait_for() {  # seconds, what, then the command that must succeed
  local bound="$1" what="$2"
  shift 2
  for _ in $(seq $((bound * 10))); do
    "$@" && return 0
    sleep 0.1
  done
  echo "rviz-view: $what did not happen within ${bound} s (logs in $logdir)" >&2
  return 1
}

pids=()  # what this script started, stopped in reverse order (and listed in started.pids)
started() { pids+=("$1"); echo "$1" >>"$logdir/started.pids"; }
stop_all() {
  local rc=$?
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do kill -INT "${pids[i]}" 2>/dev/null || true; done
  for ((i = ${#pids[@]} - 1; i >= 0; i--)); do
    for _ in $(seq 50); do kill -0 "${pids[i]}" 2>/dev/null || break; sleep 0.1; done
    kill -KILL "${pids[i]}" 2>/dev/null || true
    wait "${pids[i]}" 2>/dev/null || true
  done
  exit "$rc"
}
trap stop_all EXIT
trap 'exit 130' INT TERM

if [ -n "$master" ]; then export ROS_MASTER_URI="$master"; fi
if [ -n "${ROS_MASTER_URI:-}" ] && answers "$ROS_MASTER_URI"; then
  echo "rviz-view: using the ROS master at $ROS_MASTER_URI"
else
  if [ -z "$master" ]; then
    port="$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()')"
    export ROS_MASTER_URI="http://127.0.0.1:${port}" ROS_IP=127.0.0.1
  fi
  port="${ROS_MASTER_URI##*:}"
  port="${port%%/*}"
  export ROS_HOME="${ROS_HOME:-$logdir}"
  rosmaster --core -p "$port" >"$logdir/rosmaster.log" 2>&1 &
  started $!
  wait_for 10 "the ROS master at $ROS_MASTER_URI answering" answers "$ROS_MASTER_URI"
  echo "rviz-view: started a ROS master at $ROS_MASTER_URI"
fi
export ROS_HOME="${ROS_HOME:-$logdir}"

param_set() {  # the master at $1 holds the parameter $2
  python3 -c "import xmlrpc.client,sys; _,_,v=xmlrpc.client.ServerProxy(sys.argv[1]).hasParam('/rviz_view', sys.argv[2]); sys.exit(0 if v else 1)" \
    "$1" "$2" 2>/dev/null
}
alive() { kill -0 "$1" 2>/dev/null; }

"$STAR_ROOT/build/bin/star-deploy" "$root/cfg/deployments/prob3_rviz.xml" "${deploy_args[@]}" \
  >"$logdir/view.log" 2>&1 &
view=$!
started $view
description_published() { alive "$view" && param_set "$ROS_MASTER_URI" /robot_description; }
wait_for 30 "robot_description published by the view deployment" description_published ||
  { tail -5 "$logdir/view.log" >&2; exit 1; }

/usr/lib/robot_state_publisher/robot_state_publisher >"$logdir/robot_state_publisher.log" 2>&1 &
started $!
rviz -d "$rviz_config" >"$logdir/rviz.log" 2>&1 &
rviz=$!
started $rviz
# RViz is up when its displays subscribe: the master lists it on the planned path's topic.
rviz_subscribed() {
  alive "$rviz" && python3 -c "
import xmlrpc.client, sys
_, _, state = xmlrpc.client.ServerProxy(sys.argv[1]).getSystemState('/rviz_view')
sys.exit(0 if any(t == '/tcp_planned_path' and any(n.startswith('/rviz') for n in ns)
                  for t, ns in state[1]) else 1)" "$ROS_MASTER_URI" 2>/dev/null
}
wait_for 60 "RViz subscribing to /tcp_planned_path" rviz_subscribed ||
  { tail -5 "$logdir/rviz.log" >&2; exit 1; }
echo "rviz-view: RViz is up (logs in $logdir)"

if ((demo)); then
  echo "rviz-view: the demo's goals: $goals"
  # ToolInput sends its first goal as soon as the driver's latched status reaches it; over ROS
  # the driver's subscription to ToolInput's new tool_command publisher may not be connected
  # yet, and that goal is lost (ToolInput then times out with nothing moved). Such a run is
  # tried again; any other failure ends here.
  for attempt in 1 2 3; do
    if "$STAR_ROOT/build/bin/star-deploy" "$root/cfg/deployments/prob3_ros_input.xml" \
      --set "ToolInput.ToolEnd=$goals" --set ToolInput.SpeedScale=0.5 \
      --set ToolInput.DriverTimeout=5 >"$logdir/demo.log" 2>&1; then
      echo "rviz-view: demo done: $(tail -1 "$logdir/demo.log")"
      break
    fi
    result="$(tail -1 "$logdir/demo.log")"
    if ((attempt < 3)) && grep -q '"goals_reached":0' <<<"$result" &&
      grep -q 'goal 1: the driver did not answer' <<<"$result"; then
      echo "rviz-view: the first goal was lost before the driver's subscription connected; again"
      continue
    fi
    echo "rviz-view: the demo did not reach its goals: $result" >&2
    exit 1
  done
fi

if [ -n "$screenshot" ]; then
  # The last trace and the final state reach RViz within TcpView's TracePeriod; RViz draws at
  # 30 fps. Two seconds cover both on a loaded machine.
  sleep 2
  import -window root "$screenshot"
  echo "rviz-view: screenshot $screenshot"
  exit 0
fi
echo "rviz-view: close RViz or press Ctrl-C to stop"
wait "$rviz" || true
