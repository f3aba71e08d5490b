#!/usr/bin/env bash
# `roslaunch handseg handseg.launch` from an install prefix, as docs/ros.md sets it up (PREFIX/share
# on ROS_PACKAGE_PATH): roslaunch starts a master on a free loopback port and the node, the node
# test publishes frames to it and checks the masks, then both stop.
# Usage: run_launch_test.sh TEST PREFIX
set -euo pipefail
test=$1 prefix=$2
work=$(mktemp -d)
port=$(python3 -c 'import socket
s = socket.socket()
s.bind(("127.0.0.1", 0))
print(s.getsockname()[1])')
export ROS_MASTER_URI="http://127.0.0.1:$port" ROS_HOSTNAME=127.0.0.1 ROS_HOME="$work" ROS_LOG_DIR="$work/log"
export ROS_PACKAGE_PATH="$prefix/share${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}"
launch_pid=
cleanup() {
  [ -z "$launch_pid" ] || kill -INT "$launch_pid" 2>/dev/null || true
  wait 2>/dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT
roslaunch -p "$port" handseg handseg.launch color:=/camera/color depth:=/camera/depth \
  camera_info:=/camera/camera_info >"$work/launch.log" 2>&1 &
launch_pid=$!
if ! "$test"; then
  echo "--- roslaunch's output:"; cat "$work/launch.log"
  exit 1
fi
echo "roslaunch handseg handseg.launch from $prefix: the node published the library's masks"
