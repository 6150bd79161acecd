#!/usr/bin/env bash
# The ROS graph on the paths a user walks on the first day, from a folder of their own (not the
# package's), with the package's wrappers and roslaunch on a roscore of this test's own:
# - experiment, play, replay and drive with relative paths: the results land where the user
#   stands, and a path that does not exist is refused (exit 2) before anything starts;
# - a replay delivers /tf_static (latched in the bag, as rosbag record keeps it);
# - lockstep:=flase and rviz:=maybe refused with exit 2, nothing written;
# - a real-time experiment completes with its evaluations, without dropped observations;
# - two publishers command a real-time simulator one after the other, and it goes on;
# - sim.launch sets /use_sim_time, and a robot_state_publisher beside it warns of no delay; the
#   experiment wrapper puts it back, and a successful experiment shows no "died" banner;
# - a lockstep simulator refuses a command before any reset as such, and says when it clips one;
# - drive.launch refuses a policy of another robot at start, and ends;
# - an outside /command during a lockstep training run is refused, naming the intruder (exit 1);
# - a run's nodelet unloaded from outside is named, and the graph stops (exit 1);
# - a logger killed mid-run: the wrapper names the unclosed bag and how to reindex it;
# - a roscore gone mid-run: the run completes, exit 0, without a hang, its bag whole.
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
# wait_for_line LOG TEXT: until LOG holds TEXT (a run's progress), 30 s at most
wait_for_line() { for _ in $(seq 150); do grep -q "$2" "$1" && break; sleep 0.2; done; }
# disturbed_run LOG LINE EXPERIMENT_ARGS... -- COMMAND...: a long training run (its output in LOG)
# that COMMAND strikes once LINE is in LOG; `status` is the run's exit code.
disturbed_run() {
  local log=$1 line=$2
  shift 2
  local args=()
  while [ "$1" != "--" ]; do args+=("$1"); shift; done
  shift
  timeout 120 rosrun pomdp_rl experiment steps:=100000 "${args[@]}" >"$log" 2>&1 &
  local run=$!
  wait_for_line "$log" "$line"
  "$@" >/dev/null 2>&1
  wait $run
  status=$?
}
quick='options:={start_steps: 100, update_after: 100, eval_every: 300, eval_episodes: 1}'

# --- experiment, play, replay with relative paths ---
cases=$((cases + 1))
timeout 300 rosrun pomdp_rl experiment steps:=300 out:=runs/rel "$quick" >exp.log 2>&1
status=$?
[ "$status" -eq 0 ] && [ -f runs/rel/COMPLETE ] && [ -f runs/rel/run.bag ] && [ ! -e "$ROS_HOME/runs" ] &&
  ok "experiment out:=runs/rel: the run is in $(pwd)/runs/rel" ||
  fail "experiment out:=runs/rel: exit $status, $(ls runs/rel 2>&1 | tr '\n' ' '), $(tail -n 3 exp.log)"
cases=$((cases + 1))
! grep -q "REQUIRED process" exp.log && ! grep -q "has died" exp.log && ! rosparam get /use_sim_time >/dev/null 2>&1 &&
  ok "the experiment ends without roslaunch's died banner, /use_sim_time put back (unset)" ||
  fail "the end of a successful experiment: $(grep -E -m 3 'REQUIRED|died|WARN' exp.log), /use_sim_time $(rosparam get /use_sim_time 2>&1)"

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

# --- real time (and roswtf on its healthy graph) ---
cases=$((cases + 1))
timeout 300 rosrun pomdp_rl experiment steps:=1500 lockstep:=false out:=runs/rt bag:=false \
  "options:={start_steps: 500, update_after: 500, eval_every: 500, eval_episodes: 2}" >rt.log 2>&1 &
rt=$!
wait_for_line rt.log "sim: train episode"
timeout 60 roswtf >wtf.log 2>&1
wait $rt
status=$?
rows=$(($(wc -l <runs/rt/progress.csv 2>/dev/null || echo 1) - 1))
[ "$status" -eq 0 ] && [ "$rows" -eq 3 ] && ! grep -q "dropped" rt.log &&
  ok "a real-time experiment completes with its 3 evaluations, nothing dropped" ||
  fail "real time: exit $status, $rows evaluations, $(grep -c dropped rt.log) dropped, $(grep ERROR rt.log | head -n 2)"
cases=$((cases + 1))
grep -q "Online checks" wtf.log && ! grep -q "These nodes have died" wtf.log &&
  ok "roswtf on a running experiment's graph reports no died node" ||
  fail "roswtf: $(grep -A3 'died' wtf.log | head -n 4) $(tail -n 2 wtf.log)"

cases=$((cases + 1))
timeout 60 roslaunch pomdp_rl sim.launch lockstep:=false publish_tf:=false >sim_rt.log 2>&1 &
sim=$!
for _ in $(seq 100); do rostopic list 2>/dev/null | grep -q /sim/observation && break; sleep 0.2; done
# ROS's own robot_state_publisher beside it, on its joint states: in simulation time, no delay
timeout 30 rosrun robot_state_publisher robot_state_publisher joint_states:=sim/joint_states >rsp.log 2>&1 &
rsp=$!
sleep 1
for publisher in 1 2; do
  timeout 10 rostopic pub -1 /command std_msgs/Float64MultiArray "data: [0.1, 0.1, 0.1]" >/dev/null 2>&1
done
sleep 0.5
alive=$(timeout 10 rostopic echo -n1 /sim/observation/step 2>/dev/null | head -n 1)
transforms=$(timeout 10 rostopic echo -n1 /tf 2>/dev/null | grep -c child_frame_id)
sim_time=$(rosparam get /use_sim_time 2>&1)
kill -INT $rsp $sim
wait $rsp
wait $sim
[ -n "$alive" ] && ! grep -q "second publisher" sim_rt.log && ok "two publishers command a real-time simulator, which goes on" ||
  fail "two publishers in real time: observation '$alive', $(grep ERROR sim_rt.log | head -n 2)"
cases=$((cases + 1))
[ "$sim_time" = "true" ] && [ "$transforms" -gt 0 ] && ! grep -q "seconds old" rsp.log &&
  ok "sim.launch sets /use_sim_time: a robot_state_publisher beside it publishes /tf, no delay warning" ||
  fail "/use_sim_time '$sim_time', $transforms transforms, robot_state_publisher: $(grep -m 2 WARN rsp.log)"
rosparam delete /use_sim_time 2>/dev/null

# --- a lockstep simulator's words for a command before any reset, and for one out of range ---
cases=$((cases + 1))
ROS_NAMESPACE=fresh timeout 60 rosrun pomdp_rl sim_node __name:=sim _task:=hopper _action_timeout:=0 >fresh.log 2>&1 &
fresh=$!
said=$(timeout 40 python3 - <<'PY' 2>&1
import time
import rospy
from std_msgs.msg import Float64MultiArray, String
from pomdp_rl.srv import Reset
rospy.init_node("commander")
rospy.wait_for_service("/fresh/sim/reset", 20)
rejected = []
rospy.Subscriber("/fresh/sim/rejected", String, lambda m: rejected.append(m.data))
commands = rospy.Publisher("/fresh/command", Float64MultiArray, queue_size=10)
while commands.get_num_connections() == 0:
    time.sleep(0.05)
time.sleep(0.5)
commands.publish(Float64MultiArray(data=[0.1, 0.2, 0.3]))
time.sleep(1.0)
rospy.ServiceProxy("/fresh/sim/reset", Reset)(False)
commands.publish(Float64MultiArray(data=[3.0, 0.0, 0.0]))
time.sleep(1.0)
print(rejected)
PY
)
kill -INT $fresh
wait $fresh
grep -q "no episode has started yet" <<<"$said" && grep -q "command data\[0\] = 3 is outside its control range \[-1, 1\]: clipped to it" fresh.log &&
  ok "a command before any reset is refused as such; one out of range is clipped, and said" ||
  fail "command before a reset / out of range: rejected $said; $(grep -E 'WARN|ERROR' fresh.log | head -n 3)"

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
disturbed_run intruded.log "sim: train episode" out:=runs/intruded bag:=false -- \
  timeout 10 rostopic pub -1 /command std_msgs/Float64MultiArray "data: [0.1, 0.1, 0.1]"
[ "$status" -eq 1 ] && grep -q "/command: a second publisher, /rostopic_" intruded.log && [ ! -f runs/intruded/COMPLETE ] &&
  ok "an outside /command during lockstep training: refused, intruder named, exit 1" ||
  fail "an outside /command during training: exit $status, $(grep ERROR intruded.log | head -n 2)"

# --- a run's nodelet unloaded from outside: named, the graph stops ---
cases=$((cases + 1))
disturbed_run unloaded.log "sim: train episode" out:=runs/unloaded bag:=false -- \
  timeout 20 rosrun nodelet nodelet unload /sim /pomdp_rl_manager
[ "$status" -eq 1 ] && grep -q "/sim: unloaded from outside the run (nodelet unload)" unloaded.log &&
  ok "an outside nodelet unload of the simulator: named as such, exit 1" ||
  fail "an outside unload: exit $status, $(grep ERROR unloaded.log | head -n 2)"

# --- the logger killed (SIGKILL) in separate processes: the wrapper says how to read the bag ---
cases=$((cases + 1))
# The logger of this run, found through this test's roscore: a pattern on the command line would
# also kill the logger of another test's run on the same machine.
kill_logger() { kill -KILL "$(rosnode info /logger 2>/dev/null | sed -n 's/^Pid: //p')"; }
disturbed_run killed.log "sim: train episode 5:" out:=runs/killed separate_processes:=true -- kill_logger
[ "$status" -eq 1 ] && grep -q "runs/killed/run.bag was not closed .* \`rosbag reindex runs/killed/run.bag\` makes it readable" killed.log &&
  ok "a logger killed mid-run: exit 1, and how to reindex its bag" ||
  fail "a killed logger: exit $status, $(grep -E 'experiment:' killed.log | head -n 3)"

# --- a roscore gone mid-run: the run completes, and the verdict is its folder's ---
cases=$((cases + 1))
gone_port=$((port + 1))
ROS_MASTER_URI=http://localhost:$gone_port roscore -p $gone_port >gone_core.log 2>&1 &
gone=$!
for _ in $(seq 100); do ROS_MASTER_URI=http://localhost:$gone_port rostopic list >/dev/null 2>&1 && break; sleep 0.2; done
started=$(date +%s)
ROS_MASTER_URI=http://localhost:$gone_port timeout 120 rosrun pomdp_rl experiment steps:=3000 out:=runs/gone \
  "options:={start_steps: 500, update_after: 500, eval_every: 1000, eval_episodes: 1}" >gone.log 2>&1 &
run=$!
wait_for_line gone.log "sim: train episode 5:"
kill -INT $gone
wait $gone
wait $run
status=$?
took=$(($(date +%s) - started))
messages=$(python3 -c 'import rosbag, sys; print(rosbag.Bag(sys.argv[1]).get_message_count())' runs/gone/run.bag 2>&1)
[ "$status" -eq 0 ] && [ -f runs/gone/COMPLETE ] && [ "$took" -lt 55 ] && [ "$messages" -gt 0 ] 2>/dev/null &&
  ok "a roscore gone mid-run: the run completes, exit 0 in $took s, its bag whole ($messages messages)" ||
  fail "a roscore gone mid-run: exit $status after $took s, $(ls runs/gone | tr '\n' ' '), bag: $messages"

echo "$cases cases, $failures failure(s)"
[ "$failures" -eq 0 ]
