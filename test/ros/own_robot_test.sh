#!/usr/bin/env bash
# A robot of one's own through the ROS graph, as a user runs it: the planar quadruped's task file
# and model copied to a folder of the user's, given to the experiment wrapper by a relative path.
# The simulator, the rv stage, the agent and the bag logger run on a roscore of this test's own;
# the bag, read back with rosbag, holds the true observation (21 entries), the degraded one (the
# 10 positions rv keeps), the 8 torques, the joint states and tf of the robot's own bodies; the
# run folder keeps the task file and model. Then the robot's URDF from `urdf --task FILE` passes
# check_urdf, and a policy exported from a fully observed run of it drives the robot from its
# joint states (policy.launch input:=joint_states task:=FILE).
# Usage: own_robot_test.sh DEVEL_SETUP SOURCE_DIR
export PATH=/usr/bin:$PATH
source "$1"
source_dir=$2
set -u
work=$(mktemp -d)
port=$((11900 + RANDOM % 300))
export ROS_MASTER_URI=http://localhost:$port ROS_HOME=$work/ros_home
roscore -p $port >"$work/roscore.log" 2>&1 &
core=$!
trap 'kill $core 2>/dev/null; wait $core 2>/dev/null; rm -rf "$work"' EXIT
for _ in $(seq 100); do rostopic list >/dev/null 2>&1 && break; sleep 0.2; done
mkdir -p "$work/user/my_robot" && cd "$work/user" || exit 1
cp "$source_dir/robots/planar_quadruped/planar_quadruped.yaml" "$source_dir/robots/planar_quadruped/planar_quadruped.xml" my_robot/
failures=0
cases=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok: $*"; }

cases=$((cases + 1))
timeout 300 rosrun pomdp_rl experiment task:=my_robot/planar_quadruped.yaml variant:=rv steps:=600 out:=runs/quad \
  'options:={start_steps: 200, update_after: 200, eval_every: 300, eval_episodes: 1}' >exp.log 2>&1
status=$?
[ "$status" -eq 0 ] && [ -f runs/quad/COMPLETE ] && [ -f runs/quad/run.bag ] && [ -f runs/quad/task/planar_quadruped.yaml ] &&
  [ -f runs/quad/task/planar_quadruped.xml ] && grep -q '^task: planar_quadruped$' runs/quad/config.yaml &&
  ok "experiment task:=my_robot/planar_quadruped.yaml variant:=rv: complete, with its bag and its task file's copy" ||
  fail "experiment on a task file: exit $status, $(ls -R runs/quad 2>&1 | tr '\n' ' '), $(tail -n 3 exp.log)"

cases=$((cases + 1))
read_back=$(python3 - runs/quad/run.bag <<'PY' 2>&1
import sys
import rosbag
first = {}
counts = {}
with rosbag.Bag(sys.argv[1]) as bag:
    for topic, message, _ in bag.read_messages():
        counts[topic] = counts.get(topic, 0) + 1
        first.setdefault(topic, message)
true, seen, action = first["/sim/observation"], first["/agent/observation"], first["/agent/action"]
assert len(true.observation) == 21, len(true.observation)
assert len(seen.observation) == 10 and all(k == 0 for k in seen.entry_kinds), (len(seen.observation), seen.entry_kinds)
assert seen.entry_names[0] == "rootz.pos", seen.entry_names
assert len(action.torques) == 8, len(action.torques)
assert "back_left_hip" in first["/sim/joint_states"].name, first["/sim/joint_states"].name
frames = {t.child_frame_id for t in first["/tf"].transforms}
assert {"torso", "back_left_thigh", "front_right_shin"} <= frames, frames
# every observation reached the agent through the stage; every one but an episode's last was answered
assert counts["/sim/observation"] == counts["/agent/observation"] > counts["/agent/action"] > 0, counts
print(f"{counts['/sim/observation']} observations, {counts['/agent/action']} actions, tf frames {len(frames)}")
PY
)
[ $? -eq 0 ] && ok "the bag read back: $read_back" || fail "the bag of the robot's run: $read_back"

# The replay shows the run's own robot: robot_description from the run's copy of its task file,
# with the user's original moved away.
cases=$((cases + 1))
mv my_robot my_robot.away
rosparam delete /robot_description >/dev/null 2>&1  # the experiment's, set before
timeout 120 rosrun pomdp_rl replay runs/quad/run.bag rviz:=false rate:=20 >replay.log 2>&1 &
replay=$!
described=""
for _ in $(seq 100); do
  described=$(rosparam get /robot_description 2>/dev/null | grep -o '<robot name=\\\?"[a-z_]*' | head -n 1)
  [ -n "$described" ] && break
  sleep 0.2
done
wait $replay
status=$?
mv my_robot.away my_robot
[ "$status" -eq 0 ] && grep -q planar_quadruped <<<"$described" &&
  ok "replay of the task-file run: exit 0, robot_description of its own robot ($described) from runs/quad/task" ||
  fail "replay of the task-file run: exit $status, robot_description '$described': $(tail -n 5 replay.log)"

cases=$((cases + 1))
rosrun pomdp_rl urdf --task my_robot/planar_quadruped.yaml --out quad.urdf 2>/dev/null
checked=$(check_urdf quad.urdf 2>&1)
grep -q "robot name is: planar_quadruped" <<<"$checked" && grep -q "Successfully Parsed XML" <<<"$checked" &&
  ok "urdf --task my_robot/planar_quadruped.yaml passes check_urdf" || fail "check_urdf: $checked"

cases=$((cases + 1))
rosrun pomdp_rl train --task my_robot/planar_quadruped.yaml --steps 300 --set start_steps=100 --set update_after=100 \
  --set eval_every=300 --set eval_episodes=1 --out runs/mdp --quiet && rosrun pomdp_rl export runs/mdp --out quad.policy >/dev/null 2>&1 ||
  fail "a fully observed run of the robot, exported"
timeout 60 roslaunch pomdp_rl sim.launch task:=my_robot/planar_quadruped.yaml lockstep:=false >sim.log 2>&1 &
sim=$!
timeout 60 roslaunch pomdp_rl policy.launch policy:=quad.policy input:=joint_states task:=my_robot/planar_quadruped.yaml \
  joint_states:=/sim/joint_states >policy.log 2>&1 &
policy=$!
commands=$(timeout 30 rostopic echo -n3 /command/data 2>&1 | grep -c "^\[")
kill -INT $policy $sim 2>/dev/null
wait $policy
wait $sim
[ "$commands" -eq 3 ] && ! grep -q ERROR policy.log &&
  ok "the robot's policy drives it from its joint states (task:=my_robot/planar_quadruped.yaml)" ||
  fail "the policy on the robot's joint states: $commands commands, $(grep -m 3 ERROR policy.log sim.log)"

echo "$cases cases, $failures failure(s)"
[ "$failures" -eq 0 ]
