#!/usr/bin/env bash
# Every reader of a run folder checks it as --resume does, tried as a hostile user would: each
# tampered folder below is given to --check --resume, --resume, play, export and the ROS agent's
# play mode (experiment mode:=play); each must refuse with exit 2, naming the file or field, and
# leave the folder byte for byte as it was (links included) and write no policy file.
# - the checkpoint: another run's actor.pt, another run's whole checkpoint, the manifest deleted,
#   trainer_state.yaml edited, a replay segment cut to 100 bytes;
# - config.yaml edited: the seed, the algorithm, the variant; provenance.yaml edited or deleted;
# - links: progress.csv, episodes.csv, config.yaml and a checkpoint file replaced by links;
# - a row of progress.csv edited.
# Then a model that includes a file and a mesh from above its folder: trained, played and exported
# with the originals deleted, and an edited copy of the included file refused by every reader.
# A task name too long for a file name is refused before anything is written.
# Usage: sealed_readers_test.sh DEVEL_SETUP SOURCE_DIR
export PATH=/usr/bin:$PATH
source "$1"
source_dir=$2
set -u
bin=$(cd "$(dirname "$1")" && pwd)/lib/pomdp_rl
work=$(mktemp -d)
source "$source_dir/test/ros/ros_shell.sh"
private_roscore 11900
cd "$work" || exit 1
failures=0
cases=0
refusals=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

run=(--task hopper --algo td3 --steps 600 --set eval_every=200 --set eval_episodes=1 --set start_steps=100
     --set update_after=100 --quiet)
"$bin/train" "${run[@]}" --variant rn --seed 21 --out whole || fail "the uninterrupted run failed"
"$bin/train" "${run[@]}" --variant rn --seed 22 --out other || fail "the second run failed"


# refused_by_all FOLDER PATTERN WHAT: every reader refuses FOLDER with exit 2 and PATTERN, and
# leaves it as it was.
refused_by_all() {
  local folder=$1 pattern=$2 what=$3 before output status
  before=$(folder_state "$folder")
  local -a commands=(
    "resume-check|$bin/train --out $folder --resume --check"
    "resume|$bin/train --out $folder --resume --quiet"
    "play|$bin/play $folder --episodes 1"
    "export|$bin/export $folder --out $work/tampered.policy"
    "agent play|rosrun pomdp_rl experiment mode:=play checkpoint:=$work/$folder episodes:=1 seed:=21 variant:=rn out:=$work/agent_play"
  )
  for entry in "${commands[@]}"; do
    local name=${entry%%|*} command=${entry#*|}
    cases=$((cases + 1))
    rm -rf "$work/agent_play" "$work/tampered.policy"
    output=$($command 2>&1)
    status=$?
    if [ "$status" -ne 2 ] || ! grep -qE -- "$pattern" <<<"$output"; then
      fail "$what: $name -> exit $status (expected 2 and: $pattern): $(grep -E 'error|ERROR' <<<"$output" | head -n 3)"
    elif [ "$(folder_state "$folder")" != "$before" ]; then
      fail "$what: $name refused, but it changed the folder"
    elif [ -e "$work/tampered.policy" ]; then
      fail "$what: $name refused, but it wrote a policy file"
    else
      refusals=$((refusals + 1))
      echo "ok: $what: $name refused: $(grep -oE -- "$pattern.{0,60}" <<<"$output" | head -n 1 | cut -c1-150)"
    fi
  done
}

# A stopped run (the whole run without COMPLETE), to tamper with.
mk() { rm -rf "$1"; cp -a whole "$1"; rm "$1/COMPLETE"; }

mk e; cp other/checkpoint/actor.pt e/checkpoint/actor.pt
refused_by_all e "actor.pt.* (altered|CRC-32)" "another run's actor.pt"
mk e; rm -rf e/checkpoint; cp -a other/checkpoint e/
refused_by_all e "checkpoint: .* belongs to run [0-9a-f]+, the run of this folder is" "another run's checkpoint"
mk e; rm e/checkpoint/manifest.yaml
refused_by_all e "manifest" "manifest.yaml deleted"
mk e; sed -i 's/^episodes: .*/episodes: 7/' e/checkpoint/trainer_state.yaml
refused_by_all e "trainer_state.yaml" "trainer_state.yaml edited"
mk e; segment=$(ls e/checkpoint/replay_*.seg | head -n 1); truncate -s 100 "$segment"
refused_by_all e "replay_.*\.seg" "a replay segment cut to 100 bytes"
mk e; sed -i 's/^seed: 21/seed: 4/' e/config.yaml
refused_by_all e "seed: the run's checkpoint .* was written with 21, the run's settings now give 4" "config.yaml: seed edited"
mk e; sed -i 's/^algo: td3/algo: mtd3/' e/config.yaml
refused_by_all e "algo: the run's checkpoint .* was written with td3" "config.yaml: algo edited"
mk e; sed -i 's/^variant: rn$/variant: rn:sigma=0.5/' e/config.yaml
refused_by_all e "variant: the run's checkpoint .* was written with rn" "config.yaml: variant edited"
mk e; sed -i 's/^  commit: .*/  commit: 0123456789abcdef0123456789abcdef01234567/' e/provenance.yaml
refused_by_all e "provenance.yaml: .* \(edited since the run wrote it\)" "provenance.yaml: build commit edited"
mk e; rm e/provenance.yaml
refused_by_all e "provenance.yaml: .* is missing" "provenance.yaml deleted"
for table in progress episodes; do
  mk e; cp e/$table.csv outside_$table.csv; rm e/$table.csv; ln -s "$work/outside_$table.csv" e/$table.csv
  refused_by_all e "$table.csv: .* is a symbolic link" "$table.csv a link to a file outside"
done
mk e; cp e/config.yaml outside_config.yaml; rm e/config.yaml; ln -s "$work/outside_config.yaml" e/config.yaml
refused_by_all e "config.yaml: .* is a symbolic link" "config.yaml a link from outside"
mk e; rm e/checkpoint/actor.pt; ln -s "$work/other/checkpoint/actor.pt" e/checkpoint/actor.pt
refused_by_all e "checkpoint/actor.pt: .* is a symbolic link" "checkpoint/actor.pt a link to another run's"
mk e; sed -i '2s/^\([0-9]*\),/\1,1/' e/progress.csv
refused_by_all e "progress.csv: .* differs from what the checkpoint vouches for" "a row of progress.csv edited"
cases=$((cases + 1))
[ "$(wc -l < outside_progress.csv)" -eq "$(wc -l < whole/progress.csv)" ] &&
  echo "ok: no resume wrote through the link to outside_progress.csv" ||
  fail "a resume wrote through a link: outside_progress.csv has $(wc -l < outside_progress.csv) lines"

# --- a model whose parts lie above its folder ---
mkdir -p robot/parts robot/tasks/pole
cat > robot/parts/pole.xml <<'EOF'
<mujocoinclude>
  <body name="pole" pos="0 0 0">
    <joint name="hinge" type="hinge" axis="0 1 0" range="-90 90" limited="true" damping="0.1"/>
    <geom name="pole" type="capsule" fromto="0 0 0 0.001 0 0.6" size="0.049 0.3" mass="5"/>
    <geom name="tip" type="mesh" mesh="tet" pos="0 0 0.6" mass="0.1"/>
  </body>
</mujocoinclude>
EOF
printf 'solid tet\n' > robot/parts/tet.stl
python3 - robot/parts/tet.stl <<'EOF'
import struct, sys
# A tetrahedron as binary STL: four facets.
v = [(0, 0, 0), (0.05, 0, 0), (0, 0.05, 0), (0, 0, 0.05)]
faces = [(0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3)]
with open(sys.argv[1], "wb") as f:
    f.write(b"\0" * 80 + struct.pack("<I", len(faces)))
    for a, b, c in faces:
        f.write(struct.pack("<3f", 0, 0, 0))
        for i in (a, b, c):
            f.write(struct.pack("<3f", *v[i]))
        f.write(b"\0\0")
EOF
cat > robot/tasks/pole/pole.xml <<'EOF'
<mujoco model="pole">
  <compiler angle="degree" inertiafromgeom="true"/>
  <option timestep="0.02"/>
  <asset><mesh name="tet" file="../../parts/tet.stl"/></asset>
  <worldbody>
    <body name="cart" pos="0 0 0">
      <joint name="slider" type="slide" axis="1 0 0" range="-1 1" limited="true"/>
      <geom name="cart" type="capsule" fromto="0 0 0 0.001 0 0" size="0.1 0.1" mass="10"/>
      <include file="../../parts/pole.xml"/>
    </body>
  </worldbody>
  <actuator><motor name="slide" joint="slider" gear="100" ctrlrange="-3 3" ctrllimited="true"/></actuator>
</mujoco>
EOF
cat > robot/tasks/pole/pole.yaml <<'EOF'
name: pole
model: pole.xml
frame_skip: 2
observation:
  qpos: all
  qvel: all
reward:
  - {term: alive, healthy: 1}
healthy:
  terminate_when_unhealthy: true
  ranges:
    - {qpos: hinge, above: -0.2, below: 0.2, closed: true}
EOF
cases=$((cases + 1))
if "$bin/train" --task robot/tasks/pole/pole.yaml --algo td3 --steps 400 --set eval_every=200 --set eval_episodes=1 \
     --set start_steps=100 --set update_after=100 --quiet --seed 21 --out parts >train_parts.log 2>&1; then
  echo "ok: a model with an include and a mesh above its folder trains: $(cd parts && find task -type f | sort | tr '\n' ' ')"
else
  fail "the model with parts above its folder did not train: $(cat train_parts.log)"
fi
mv robot robot.moved  # the originals gone
cases=$((cases + 1))
"$bin/play" parts --episodes 1 >play_parts.log 2>&1 && echo "ok: played with the originals gone: $(tail -n 1 play_parts.log)" ||
  fail "play with the originals gone: $(cat play_parts.log)"
cases=$((cases + 1))
"$bin/export" parts --out parts.policy >export_parts.log 2>&1 && [ -s parts.policy ] &&
  echo "ok: exported with the originals gone: $(cat export_parts.log)" || fail "export with the originals gone: $(cat export_parts.log)"
rm -f parts.policy parts/COMPLETE
cases=$((cases + 1))
"$bin/train" --out parts --resume --check >check_parts.log 2>&1 && echo "ok: the run resumes with the originals gone" ||
  fail "--check --resume with the originals gone: $(cat check_parts.log)"
included=$(cd parts && find task -name pole.xml -path '*parts*')
sed -i 's/range="-90 90"/range="-45 45"/' "parts/$included"
for entry in "resume-check|$bin/train --out parts --resume --check" "resume|$bin/train --out parts --resume --quiet" \
             "play|$bin/play parts --episodes 1" "export|$bin/export parts --out $work/tampered.policy"; do
  name=${entry%%|*}
  cases=$((cases + 1))
  output=$(${entry#*|} 2>&1)
  status=$?
  if [ "$status" -eq 2 ] && grep -qE "model_file[.]files[.][.][.]/[.][.]/parts/pole[.]xml[.]crc32: the run's checkpoint .* was written with [0-9a-f]+, the run's settings now give [0-9a-f]+" <<<"$output" && [ ! -e tampered.policy ]; then
    refusals=$((refusals + 1))
    echo "ok: the included file edited in the run's copy: $name refused"
  else
    fail "the included file edited in the run's copy: $name -> exit $status: $output"
  fi
done

# --- names checked before anything is written ---
mv robot.moved robot
sed "s/^name: pole/name: $(printf 'p%.0s' $(seq 5000))/" robot/tasks/pole/pole.yaml > robot/tasks/pole/long.yaml
cases=$((cases + 1))
output=$("$bin/train" --task robot/tasks/pole/long.yaml --algo td3 --steps 400 --out long 2>&1)
status=$?
[ "$status" -eq 2 ] && grep -q "name: must be 1 to 64" <<<"$output" && [ ! -e long ] &&
  echo "ok: a task name of 5000 characters refused, nothing written" ||
  fail "a task name of 5000 characters: exit $status, long exists: $([ -e long ] && echo yes || echo no): $output"

echo "$cases cases, $refusals refusals, $failures failure(s)"
[ "$failures" -eq 0 ]
