#!/usr/bin/env bash
# Starts a ROS master on a free port and the handseg node on it (its inputs remapped to
# /camera/*), runs the node test against it, and stops both.
# Usage: run_node_test.sh TEST NODE_COMMAND...   (the node, or `nodelet standalone handseg/...`)
set -euo pipefail
test=$1
shift
work=$(mktemp -d)
port=$(python3 -c 'import socket
s = socket.socket()
s.bind(("127.0.0.1", 0))
print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_HOSTNAME=127.0.0.1 ROS_HOME="$work" ROS_LOG_DIR="$work/log"
pids=()
cleanup() {
  for pid in "${pids[@]}"; do kill "$pid" 2>/dev/null || true; done
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
rosmaster --core -p "$port" >"$work/master.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do
  python3 -c "import xmlrpc.client as x; x.ServerProxy('$ROS_MASTER_URI').getPid('/t')" \
    >/dev/null 2>&1 && break
  sleep 0.1
done
"$@" __name:=handseg color:=/camera/color depth:=/camera/depth camera_info:=/camera/camera_info \
  >"$work/node.log" 2>&1 &
pids+=($!)
if ! "$test"; then
  echo "--- handseg_node's output:"; cat "$work/node.log"
  exit 1
fi
