# Source me: starts a ROS master on a free loopback port for this shell (and its children),
# exports ROS_MASTER_URI and ROS_IP, and stops the master when the shell exits.
_star_port="$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1]); s.close()')"
export ROS_MASTER_URI="http://127.0.0.1:${_star_port}"
export ROS_IP=127.0.0.1
export ROS_HOME="${ROS_HOME:-$(mktemp -d)}"
rosmaster --core -p "${_star_port}" >"${ROS_HOME}/rosmaster.log" 2>&1 &
STAR_ROSMASTER_PID=$!
# The trap keeps the shell's own exit status (wait would otherwise leave the master's 143).
trap '_star_rc=$?; kill "${STAR_ROSMASTER_PID}" 2>/dev/null || true; wait "${STAR_ROSMASTER_PID}" 2>/dev/null || true; exit "${_star_rc}"' EXIT
for _ in $(seq 100); do  # wait until it answers
  python3 -c "import xmlrpc.client,sys; xmlrpc.client.ServerProxy('${ROS_MASTER_URI}').getPid('/star')" \
    >/dev/null 2>&1 && break
  sleep 0.1
done
echo "ROS master: ${ROS_MASTER_URI} (pid ${STAR_ROSMASTER_PID})"
unset _star_port
