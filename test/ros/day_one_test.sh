#!/usr/bin/env bash
# The ROS graph on the paths a user walks on the first day, from a folder of their own (not the
# package's), with the package's wrappers and roslaunch on a roscore of this test's own:
# - experiment, play, replay and drive with relative paths: the results land where the user
#   stands, and a path that does not exist is refused (exit 2) before anything starts;
# - a replay delivers /tf_static (latched in the bag, as rosbag record keeps it);
# - lockstep:=flase and rviz:=maybe refused with exit 2, nothing written;
# - a real-time experiment completes with its evaluations, without dropped observations;
# - two publishers command a real-time simulator one after the other, and it goes on;
# - drive.launch refuses a policy of another robot at start, and ends;
# - an outside /command during a lockstep training run is refused, naming the intruder (exit 1).
# Usage: day_one_test.sh DEVEL_SETUP (the devel space's setup.bash)
export PATH=/usr/bin:$PATH
source "$1"
set -u
work=$(mktemp -d)
port=$((11600 + RANDOM % 300))
export ROS_MASTER_URI=http://localhost:$port ROS_HOME=$work/ros_home
roscore -p $port >"$work/roscore.log" 2>&1 &
core=$!
trap 'kill $core 2>/dev/null; wait $core 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 100); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done
mkdir "$work/user" && cd "$work/user" || exit 1
failures=0
cases=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok: $*"; }
quick='options:={start_steps: 100, update_after: 100, eval_every: 300, eval_episodes: 1}'

# --- experiment, play, replay with relative paths ---
cases=$((cases + 1))
timeout 300 rosrun pomdp_rl experiment steps:=300 out:=runs/rel "$quick" >exp.log 2>&1
status=$?
[ "$status" -eq 0 ] && [ -f runs/rel/COMPLETE ] && [ -f runs/rel/run.bag ] && [ ! -e "$ROS_HOME/runs" ] &&
  ok "experiment out:=runs/rel: the run is in $(pwd)/runs/rel" ||
  fail "experiment out:=runs/rel: exit $status, $(ls runs/rel 2>&1 | tr '\n' ' '), $(tail -n 3 exp.log)"

cases=$((cases + 1))
timeout 120 rosrun pomdp_rl experiment mode:=play checkpoint:=runs/rel episodes:=1 bag:=false >play.log 2>&1 &&
  ok "experiment mode:=play checkpoint:=runs/rel" || fail "play with a relative checkpoint: $(tail -n 3 play.log)"
cases=$((cases + 1))
timeout 60 rosrun pomdp_rl experiment mode:=play checkpoint:=runs/none episodes:=1 bag:=false >play_bad.log 2>&1
status=$?
[ "$status" -eq 2 ] && grep -q "checkpoint: runs/none .* is not a results folder" play_bad.log &&
  ok "a checkpoint that does not exist: exit 2" || fail "play checkpoint:=runs/none: exit $status, $(tail -n 2 play_bad.log)"

cases=$((cases + 1))
latching=$(python3 -c 'import rosbag, sys
print(next(c.header.get("latching") for c in rosbag.Bag(sys.argv[1])._connections.values() if c.topic == "/tf_static"))' runs/rel/run.bag 2>&1)
[ "$latching" = "b'1'" ] || [ "$latching" = "1" ] && ok "the bag's /tf_static connection is latching" ||
  fail "the bag's /tf_static connection is not latching: $latching"
cases=$((cases + 1))
timeout 120 rosrun pomdp_rl replay runs/rel/run.bag rviz:=false rate:=0.2 >replay.log 2>&1 &
replay=$!
sleep 4
echoed=$(timeout 20 rostopic echo -n1 /tf_static 2>&1 | head -n 3)
wait $replay
status=$?
[ "$status" -eq 0 ] && grep -q "transforms:" <<<"$echoed" && ok "replay runs/rel/run.bag delivers /tf_static to a late subscriber" ||
  fail "replay of a relative bag: exit $status, /tf_static: $echoed, $(tail -n 3 replay.log)"

# --- arguments checked by the wrapper ---
for bad in lockstep:=flase rviz:=maybe bag:=nope; do
  cases=$((cases + 1))
  timeout 60 rosrun pomdp_rl experiment steps:=300 out:=runs/bad "$bad" >bad.log 2>&1
  status=$?
  name=${bad%%:=*}
  [ "$status" -eq 2 ] && grep -q "$name: '${bad#*:=}'; allowed: true, false" bad.log && [ ! -e runs/bad ] &&
    ok "$bad refused with exit 2, nothing written" || fail "$bad: exit $status, $(head -n 2 bad.log)"
done

# --- real time ---
cases=$((cases + 1))
timeout 300 rosrun pomdp_rl experiment steps:=1500 lockstep:=false out:=runs/rt bag:=false \
  "options:={start_steps: 500, update_after: 500, eval_every: 500, eval_episodes: 2}" >rt.log 2>&1
status=$?
rows=$(($(wc -l <runs/rt/progress.csv 2>/dev/null || echo 1) - 1))
[ "$status" -eq 0 ] && [ "$rows" -eq 3 ] && ! grep -q "dropped" rt.log &&
  ok "a real-time experiment completes with its 3 evaluations, nothing dropped" ||
  fail "real time: exit $status, $rows evaluations, $(grep -c dropped rt.log) dropped, $(grep ERROR rt.log | head -n 2)"

cases=$((cases + 1))
timeout 60 roslaunch pomdp_rl sim.launch lockstep:=false >sim_rt.log 2>&1 &
sim=$!
for _ in $(seq 100); do rostopic list 2>/dev/null | grep -q /sim/observation && break; sleep 0.2; done
sleep 1
for publisher in 1 2; do
  timeout 10 rostopic pub -1 /command std_msgs/Float64MultiArray "data: [0.1, 0.1, 0.1]" >/dev/null 2>&1
done
sleep 0.5
alive=$(timeout 10 rostopic echo -n1 /sim/observation/step 2>/dev/null | head -n 1)
kill -INT $sim
wait $sim
[ -n "$alive" ] && ! grep -q "second publisher" sim_rt.log && ok "two publishers command a real-time simulator, which goes on" ||
  fail "two publishers in real time: observation '$alive', $(grep ERROR sim_rt.log | head -n 2)"

# --- drive.launch: a relative policy, a policy of another robot ---
rosrun pomdp_rl export runs/rel --out hopper.policy >/dev/null || fail "export of runs/rel"
cases=$((cases + 1))
timeout 60 roslaunch pomdp_rl drive.launch policy:=hopper.policy task:=hopper episodes:=1 >drive.log 2>&1
grep -q "sim: 1 episodes done" drive.log && ok "drive.launch policy:=hopper.policy" || fail "drive with a relative policy: $(grep ERROR drive.log | head -n 2)"
cases=$((cases + 1))
timeout 60 roslaunch pomdp_rl drive.launch policy:=hopper.policy task:=walker2d episodes:=1 >drive_other.log 2>&1
status=$?
[ "$status" -ne 124 ] && grep -q "task: the robot is walker2d; this policy (.*hopper.policy) was trained on hopper" drive_other.log &&
  ok "drive.launch refuses a hopper policy for walker2d at start, and ends" ||
  fail "drive with another robot's policy: exit $status, $(grep ERROR drive_other.log | head -n 2)"

# --- an outside /command during a lockstep training run ---
cases=$((cases + 1))
timeout 120 rosrun pomdp_rl experiment steps:=100000 out:=runs/intruded bag:=false >intruded.log 2>&1 &
run=$!
for _ in $(seq 150); do grep -q "sim: train episode" intruded.log && break; sleep 0.2; done
timeout 10 rostopic pub -1 /command std_msgs/Float64MultiArray "data: [0.1, 0.1, 0.1]" >/dev/null 2>&1
wait $run
status=$?
[ "$status" -eq 1 ] && grep -q "/command: a second publisher, /rostopic_" intruded.log && [ ! -f runs/intruded/COMPLETE ] &&
  ok "an outside /command during lockstep training: refused, intruder named, exit 1" ||
  fail "an outside /command during training: exit $status, $(grep ERROR intruded.log | head -n 2)"

echo "$cases cases, $failures failure(s)"
[ "$failures" -eq 0 ]
