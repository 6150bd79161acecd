#!/usr/bin/env bash
# A robot of one's own through the tools, as a user gives it: a task file and its model copied
# to a folder of their own, given by a relative path from another folder; the run keeps both,
# resumes and plays without them, refuses an edited copy; a URDF robot trained 10k steps; and bad
# task files refused with exit 2, naming the file and the field, before anything is written.
# Usage: task_file_cli_test.sh TRAIN PLAY ROLLOUT URDF SOURCE_DIR
set -u
train=$1 play=$2 rollout=$3 urdf=$4 source_dir=$5
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
source "$(dirname "$0")/results_files.sh"

mkdir -p "$work/robots" "$work/elsewhere"
cp -r "$source_dir/robots/planar_quadruped" "$source_dir/robots/urdf_crawler" "$work/robots/"
cd "$work/elsewhere"

# --describe says a file goes where a task name goes.
"$train" --describe | grep -q '"task_files"' || fail "--describe does not say that a task file is accepted"

# A short run from a relative path in another folder: the folder keeps the file and the model.
"$train" --task ../robots/planar_quadruped/planar_quadruped.yaml --algo td3 --steps 1200 --set eval_every=600 \
  --set start_steps=500 --set eval_episodes=1 --out run --quiet || fail "train on a task file failed"
[ -f run/task/planar_quadruped.yaml ] && [ -f run/task/planar_quadruped.xml ] || fail "the run keeps no copy of its task file and model: $(ls -R run)"
grep -q '^task: planar_quadruped$' run/config.yaml || fail "config.yaml does not name the task by the file's name: $(head -3 run/config.yaml)"
grep -q '^task_file: task/planar_quadruped.yaml$' run/config.yaml || fail "config.yaml does not name the run's copy"
cmp -s run/task/planar_quadruped.xml ../robots/planar_quadruped/planar_quadruped.xml || fail "the model's copy differs"

# killed_at_1200 FOLDER: the quadruped's 2400-step run in FOLDER, killed with SIGKILL once its
# step-1200 evaluation (and checkpoint) is written.
killed_at_1200() {
  "$train" --task ../robots/planar_quadruped/planar_quadruped.yaml --algo td3 --steps 2400 --set eval_every=600 \
    --set start_steps=500 --set eval_episodes=1 --out "$1" --quiet &
  local pid=$!
  while kill -0 "$pid" 2>/dev/null && ! grep -q '^1200,' "$1/progress.csv" 2>/dev/null; do sleep 0.1; done
  kill -KILL "$pid" 2>/dev/null
  wait "$pid" 2>/dev/null
}

# Killed, the originals gone, resumed from the run's copy from yet another folder: the same rows
# as a run never stopped.
"$train" --task ../robots/planar_quadruped/planar_quadruped.yaml --algo td3 --steps 2400 --set eval_every=600 \
  --set start_steps=500 --set eval_episodes=1 --out whole --quiet || fail "the whole run failed"
killed_at_1200 stopped
mv ../robots ../robots.away
(cd / && "$train" --out "$work/elsewhere/stopped" --resume --quiet) || fail "the resume without the original task file failed"
for f in progress.csv episodes.csv; do
  cmp -s <(strip_wall stopped/$f) <(strip_wall whole/$f) || fail "the resumed run's $f differs from the whole run's"
done
"$play" stopped --episodes 1 >/dev/null || fail "play without the original task file failed"
mv ../robots.away ../robots

# An edited copy is refused by content, naming task_file; the folder is left as it was.
killed_at_1200 edited
sed -i 's/control_cost: 0.1/control_cost: 0.2/' edited/task/planar_quadruped.yaml
before=$(ls -l edited | md5sum)
expect_refused "task_file.crc32: the run's checkpoint .* was written with [0-9a-f]+" --out edited --resume
[ "$(ls -l edited | md5sum)" = "$before" ] || fail "a refused resume changed the folder"
# Nor is it played or exported as the run.
train=$play expect_refused "task_file.crc32: the run's checkpoint .* was written with [0-9a-f]+, the run's settings now give [0-9a-f]+ \(config.yaml, a variant, the task file or a model file changed" edited --episodes 1
train=$(dirname "$play")/export expect_refused "task_file.crc32: the run's checkpoint .* was written with [0-9a-f]+" edited --out "$work/edited.policy"
[ ! -e "$work/edited.policy" ] || fail "export of an edited run wrote $work/edited.policy"

# A URDF robot: the urdf block gives its root, floor and motors; trained 10k steps.
"$train" --task ../robots/urdf_crawler/urdf_crawler.yaml --algo td3 --steps 10000 --set eval_every=5000 \
  --set eval_episodes=2 --out crawler --quiet || fail "train on the URDF robot failed"
[ -f crawler/COMPLETE ] && [ -f crawler/task/urdf_crawler.urdf ] || fail "the URDF run is not complete with its copy: $(ls -R crawler)"
[ "$(wc -l < crawler/progress.csv)" -eq 3 ] || fail "the URDF run has not 2 evaluations: $(cat crawler/progress.csv)"

# The other tools take the file too.
"$rollout" --task ../robots/urdf_crawler/urdf_crawler.yaml --episodes 2 --variant rv --quiet | grep -q "^rv: return" ||
  fail "rollout on a task file failed"
"$urdf" --task ../robots/planar_quadruped/planar_quadruped.yaml | grep -q '<robot name="planar_quadruped">' ||
  fail "urdf on a task file failed"

# Bad task files: exit 2 naming the file and the field, nothing written.
bad() {  # bad NAME OLD NEW PATTERN: the quadruped's file with OLD replaced by NEW is refused
  local name=$1 old=$2 new=$3 pattern=$4
  mkdir -p "$work/bad"
  cp ../robots/planar_quadruped/planar_quadruped.xml "$work/bad/"
  local file="$work/bad/$name.yaml"
  python3 - "$old" "$new" ../robots/planar_quadruped/planar_quadruped.yaml "$file" <<'PY'
import sys
old, new, source, target = sys.argv[1:]
text = open(source).read()
assert old in text, old
open(target, "w").write(text.replace(old, new, 1))
PY
  expect_refused "task: $file: $pattern" --task "$file" --out "$work/bad_run"
  [ ! -e "$work/bad_run" ] || fail "a refused task file left $work/bad_run behind"
}
bad unknown_key "frame_skip: 5" "frame_skips: 5" "frame_skips: unknown key \(allowed: name, title"
bad no_such_joint "forward: {qpos: rootx}" "forward: {qpos: root_x}" \
  "forward.qpos: the model has no hinge or slide joint and no qpos entry 'root_x' \(allowed: rootx.pos"
bad no_such_body "forward: {qpos: rootx}" "forward: {body: trunk, axis: x}" "forward.body: the model has no body 'trunk' \(allowed: world, torso"
bad index_out_of_range "qpos: {from: 1}" "qpos: [1, 11]" "observation.qpos: index 11 is out of range \(qpos has 11 entries, 0-10\)"
bad nan_weight "control_cost: 0.1" "control_cost: .nan" "reward\[1\].control_cost: must be a finite decimal number"
bad model_does_not_load "model: planar_quadruped.xml" "model: absent.xml" "model: cannot load MJCF file '$work/bad/absent.xml'"
bad urdf_for_mjcf "frame_skip: 5" $'urdf: {root: free}\nframe_skip: 5' "urdf: goes with a URDF model \(a .urdf file\) only"
# URDF: a control range with low >= high, a joint type MuJoCo cannot take, a motor on no joint.
mkdir -p "$work/bad_urdf"
cp ../robots/urdf_crawler/urdf_crawler.urdf "$work/bad_urdf/"
sed 's/{joint: back_knee, gear: 20, ctrl: \[-1, 1\]}/{joint: back_knee, gear: 20, ctrl: [1, -1]}/' \
  ../robots/urdf_crawler/urdf_crawler.yaml > "$work/bad_urdf/ctrl.yaml"
expect_refused "task: $work/bad_urdf/ctrl.yaml: urdf.actuators\[1\].ctrl: needs low < high, got \[1, -1\]" \
  --task "$work/bad_urdf/ctrl.yaml" --out "$work/bad_run"
sed 's/{joint: back_knee,/{joint: back_ankle,/' ../robots/urdf_crawler/urdf_crawler.yaml > "$work/bad_urdf/motor.yaml"
expect_refused "task: $work/bad_urdf/motor.yaml: urdf.actuators\[1\].joint: .* has no moving joint 'back_ankle' \(allowed: back_hip, back_knee, front_hip, front_knee\)" \
  --task "$work/bad_urdf/motor.yaml" --out "$work/bad_run"
sed 's/<joint name="back_knee" type="revolute">/<joint name="back_knee" type="spherical">/' \
  ../robots/urdf_crawler/urdf_crawler.urdf > "$work/bad_urdf/spherical.urdf"
sed 's/model: urdf_crawler.urdf/model: spherical.urdf/' ../robots/urdf_crawler/urdf_crawler.yaml > "$work/bad_urdf/spherical.yaml"
expect_refused "task: $work/bad_urdf/spherical.yaml: model: '$work/bad_urdf/spherical.urdf': joint 'back_knee' has type 'spherical', which MuJoCo cannot take \(allowed: revolute, continuous, prismatic, fixed, floating, planar\)" \
  --task "$work/bad_urdf/spherical.yaml" --out "$work/bad_run"
[ ! -e "$work/bad_run" ] || fail "a refused task file left $work/bad_run behind"

echo "$cases refusals checked, $failures failure(s)"
[ "$failures" -eq 0 ]
