#!/usr/bin/env bash
# The ROS node live (docs/ros.md): a short simulated bag (`fire_livwo sim`), roscore on loopback
# at a free port (its home and logs in WORK), fire_livwo_node with the simulator preset, the bag
# replayed with `rosbag play`, and the node's output topics checked by check_ros_topics.py
# (odometry count, finite, close to the simulator's ground truth; path grows; mode known; TF,
# scans, map, O_G), after a cloud that does not decode was sent (refused, logged and counted,
# the node lives on). Fails when the node publishes nothing. roscore, the node and the checker are
# stopped on every exit path; the whole test is bounded by TIMEOUT_S.
#   check_ros_node.sh --node NODE --cli CLI --preset simulator.yaml --checker check.py --work DIR
#                     [--scenario corridor] [--duration 15] [--mode livw] [--timeout 240]
#                     [--launch config/ros/fire_livwo.launch --package-path BUILD/ros]
# With --launch the node is started by roslaunch from the launch file (found as the package
# fire_livwo on --package-path), else directly.
set -euo pipefail

scenario=corridor
duration=15
mode=livw
timeout_s=240
min_odometry=100
max_error_m=0.5
while (($# > 0)); do
  case "$1" in
    --node) node="$2" ;;
    --cli) cli="$2" ;;
    --preset) preset="$2" ;;
    --checker) checker="$2" ;;
    --work) work="$2" ;;
    --scenario) scenario="$2" ;;
    --duration) duration="$2" ;;
    --mode) mode="$2" ;;
    --timeout) timeout_s="$2" ;;
    --launch) launch="$2" ;;
    --package-path) package_path="$2" ;;
    *) echo "check_ros_node.sh: unknown argument '$1'" >&2; exit 2 ;;
  esac
  shift 2
done
for v in node cli preset checker work; do
  if [ -z "${!v:-}" ]; then echo "check_ros_node.sh: --$v is required" >&2; exit 2; fi
done

rm -rf "$work"
mkdir -p "$work"
# Every process is started in its own process group (setsid) and stopped as a group: roscore's
# rosmaster and rosout, rosbag's player and the watchdog's sleep go with their parents.
pgids=()
start() {  # start LOG CMD...: runs CMD in the background, its pid (= group) in $started
  local log="$1"
  shift
  setsid "$@" > "$log" 2>&1 < /dev/null &
  started=$!
  pgids+=("$started")
}
alive() {  # alive PGID: a process of the group is running (zombies do not count)
  ps -e -o pgid=,stat= | awk -v g="$1" '$1 == g && $2 !~ /^Z/ { found = 1 } END { exit !found }'
}
descendants() {  # descendants PID: every process below PID (roslaunch puts its children in
  local c          # sessions of their own, out of the group)
  for c in $(ps -o pid= --ppid "$1" 2>/dev/null); do
    echo "$c"
    descendants "$c"
  done
}
stop_all() {
  local p i
  local -a below=()
  for p in "${pgids[@]}"; do below+=($(descendants "$p")); done
  # Newest first (the checker and the node before roscore), one at a time: SIGINT (roscpp and
  # roslaunch shut down cleanly on it), then SIGTERM, then SIGKILL for what is left.
  for ((i = ${#pgids[@]} - 1; i >= 0; i--)); do
    p="${pgids[i]}"
    kill -INT -- "-$p" 2>/dev/null || true
    for _ in $(seq 50); do alive "$p" || break; sleep 0.1; done
    kill -TERM -- "-$p" 2>/dev/null || true
    for _ in $(seq 30); do alive "$p" || break; sleep 0.1; done
    kill -KILL -- "-$p" 2>/dev/null || true
    wait "$p" 2>/dev/null || true
  done
  for p in "${below[@]}"; do  # still there, and still ours (rosmaster, rosout, play)
    if ps -o cmd= -p "$p" 2>/dev/null | grep -q ros; then kill -KILL "$p" 2>/dev/null || true; fi
  done
  pgids=()
}
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  stop_all
  if ((rc != 0)); then
    [ -f "$work/timeout" ] && echo "check_ros_node.sh: timeout after ${timeout_s} s"
    echo "---- node log ($work/node.log, last 40 lines)"
    tail -n 40 "$work/node.log" 2>/dev/null || true
    echo "---- roscore log (last 10 lines)"
    tail -n 10 "$work/roscore.log" 2>/dev/null || true
  fi
  exit "$rc"
}
trap cleanup EXIT
trap 'exit 130' INT TERM
# The whole test's deadline: a watchdog that interrupts this script (waits below are
# interruptible: every long step runs in the background).
start /dev/null bash -c "sleep $timeout_s; touch '$work/timeout'; kill -TERM $$"

echo "== simulate $duration s of '$scenario'"
start "$work/sim.log" "$cli" sim --scenario "$scenario" --duration "$duration" --out "$work/sim"
wait "$started" || { cat "$work/sim.log"; exit 1; }
bag="$work/sim/sim.bag"
[ -f "$bag" ] || { echo "no $bag"; exit 1; }

port="$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')"
export ROS_MASTER_URI="http://127.0.0.1:$port"
export ROS_IP=127.0.0.1
unset ROS_HOSTNAME
export ROS_HOME="$work/ros_home"
export ROS_LOG_DIR="$work/ros_log"
mkdir -p "$ROS_HOME" "$ROS_LOG_DIR"

echo "== roscore on $ROS_MASTER_URI"
start "$work/roscore.log" roscore -p "$port"
roscore_pid="$started"
for i in $(seq 200); do
  if timeout 5 rostopic list > /dev/null 2>&1; then break; fi
  kill -0 "$roscore_pid" 2>/dev/null || { echo "roscore exited"; cat "$work/roscore.log"; exit 1; }
  if ((i == 200)); then echo "roscore did not answer within 20 s"; exit 1; fi
  sleep 0.1
done

echo "== fire_livwo_node --mode $mode"
if [ -n "${launch:-}" ]; then
  echo "   (roslaunch $launch)"
  ROS_PACKAGE_PATH="${package_path:?--launch needs --package-path}${ROS_PACKAGE_PATH:+:$ROS_PACKAGE_PATH}" \
    start "$work/node.log" roslaunch "$launch" config:="$preset" mode:="$mode" \
    calib:="$work/sim/calibration.yaml" ground_truth:="$work/sim/ground_truth.tum"
else
  start "$work/node.log" "$node" __name:=fire_livwo _config:="$preset" _mode:="$mode" \
    _calib:="$work/sim/calibration.yaml" _ground_truth:="$work/sim/ground_truth.tum"
fi
node_pid="$started"

start "$work/check.log" /usr/bin/python3 "$checker" --gt "$work/sim/ground_truth.tum" \
  --min-odometry "$min_odometry" --max-error-m "$max_error_m" --min-problems 1 \
  --ready-file "$work/ready" \
  --stop-file "$work/stop" --timeout-s "$timeout_s"
checker_pid="$started"
for i in $(seq 600); do
  [ -f "$work/ready" ] && break
  kill -0 "$node_pid" 2>/dev/null || { echo "the node exited before publishing"; exit 1; }
  kill -0 "$checker_pid" 2>/dev/null || { cat "$work/check.log"; echo "the checker exited"; exit 1; }
  if ((i == 600)); then echo "the node published no status within 60 s"; exit 1; fi
  sleep 0.1
done

echo "== a cloud that does not decode (width 10, no data): refused and counted, not fatal"
start "$work/bad.log" rostopic pub -1 /lidar/points sensor_msgs/PointCloud2 \
  "{header: {stamp: {secs: 1}}, height: 1, width: 10, point_step: 16, row_step: 160, data: []}"
wait "$started" || { cat "$work/bad.log"; echo "rostopic pub failed"; exit 1; }

echo "== rosbag play (IMU, LiDAR, wheel)"
start "$work/play.log" rosbag play --quiet --wait-for-subscribers "$bag" \
  --topics /imu/data /lidar/points /wheel/odom
wait "$started" || { cat "$work/play.log"; echo "rosbag play failed"; exit 1; }
sleep 2  # the node drains its re-sorting window after 0.5 s without input
kill -0 "$node_pid" 2>/dev/null || { echo "the node died during the replay"; exit 1; }
touch "$work/stop"
rc=0
wait "$checker_pid" || rc=$?
cat "$work/check.log"
echo "-- node log: refused input and errors"
grep -E "input refused|pipeline refused|FATAL|ERROR" "$work/node.log" | head -n 5 || true
if ! grep -q "input refused: topic '/lidar/points'.*data holds 0 bytes" "$work/node.log"; then
  echo "check_ros_node.sh: the node did not log the refused cloud"
  exit 1
fi
if ((rc != 0)); then echo "check_ros_node.sh: the output topics failed the checks"; exit 1; fi
stop_all  # the node logs its counts when it shuts down
grep -a "frames, .* poses published" "$work/node.log" || true
echo "check_ros_node.sh: passed"
