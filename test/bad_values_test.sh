#!/usr/bin/env bash
# Values that would make a run non-finite, hang or fail half-way, tried as a hostile user would:
# each refused before anything is written, with exit 2 and a message naming the field, and no
# results folder left behind. (Refusals of tampered run folders: test/ros/sealed_readers_test.sh.)
# Usage: bad_values_test.sh TRAIN ROLLOUT SOURCE_DIR
set -u
train=$1
rollout=$2
source_dir=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
failures=0
cases=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
source "$source_dir/test/results_files.sh"

# refused_clean PATTERN ARGS...: train ARGS --out out refused (exit 2, PATTERN) and no out/ left.
refused_clean() {
  local pattern=$1
  shift
  expect_refused "$pattern" "$@" --out out
  [ -e out ] && { fail "a refused start left out/: $(ls -A out | tr '\n' ' ')"; rm -rf out; }
}
short=(--task hopper --steps 400 --set eval_every=200 --set eval_episodes=1 --set start_steps=100 --quiet)

refused_clean "fd:dt must be in \[1e-06, 1000000\], got 1e-300" "${short[@]}" --observer 'fd:dt=1e-300'
refused_clean "log_std_init: must be in \[-20, 2\], got 1000" --task hopper --steps 400 --algo ppo --set log_std_init=1000
refused_clean "width: networks of these layer sizes need about .* GiB" "${short[@]}" --algo lstm_td3 --set width=100000000
refused_clean "variant: dly:k must be a decimal integer \(digits only\), got '1e3'" "${short[@]}" --variant 'dly:k=1e3'
refused_clean "observer: stack:k must be a decimal integer \(digits only\), got '1e1'" "${short[@]}" --observer 'stack:1e1'
refused_clean "variant: 'mdp' stands alone \(no stage at all\)" "${short[@]}" --variant 'mdp+mdp+rv+rv'
refused_clean "observer: 'none' stands alone \(no stage at all\)" "${short[@]}" --observer 'none+stack:2'
: > empty.yaml
refused_clean "config: empty.yaml holds no options" --config empty.yaml
printf '? [a, b]\n: 1\n' > complex.yaml
refused_clean "config: complex.yaml: line 1 has a key that is not a name" --config complex.yaml
mkdir folder_model
refused_clean "model_path: cannot load MJCF file 'folder_model': it is a folder, not a file" "${short[@]}" --set model_path=folder_model
ln -s nowhere dangling
expect_refused "out: dangling is a symbolic link to nowhere, which does not exist" "${short[@]}" --out dangling
[ -L dangling ] && [ ! -e nowhere ] || fail "the refused start on a dangling link changed it"

# Task files whose values would make every step hang or every episode unstable.
task_with() {  # task_with NAME SED: Hopper's task file with the model's absolute path, edited
  sed "s|model: ../../models/hopper.xml|model: $source_dir/models/hopper.xml|; $2" \
    "$source_dir/config/tasks/hopper.yaml" > "$1.yaml"
}
task_with skip 's/^frame_skip: .*/frame_skip: 1000000000/'
refused_clean "frame_skip: must be an integer in \[1, 1000\], got 1000000000" --task skip.yaml --steps 400
task_with noise 's/qpos: {uniform: [^}]*}/qpos: {uniform: 1e300}/'
refused_clean "reset_noise.qpos.uniform: must be in \[0, 10\]" --task noise.yaml --steps 400
task_with long "s/^name: hopper/name: $(printf 'h%.0s' $(seq 5000))/"
refused_clean "name: must be 1 to 64 lower-case letters" --task long.yaml --steps 400
# A model of 20,000 position entries (2,857 free bodies).
python3 - big.xml <<'PY'
import sys
bodies = "".join(f'<body name="b{i}" pos="{i * 0.1} 0 1"><freejoint/><geom size="0.05" mass="1"/></body>'
                 for i in range(2857))
open(sys.argv[1], "w").write(f'<mujoco model="big"><worldbody><body name="cart"><joint name="s" type="slide" '
                             f'axis="1 0 0"/><geom size="0.1" mass="1"/></body>{bodies}</worldbody><actuator>'
                             f'<motor joint="s" ctrlrange="-1 1" ctrllimited="true"/></actuator></mujoco>')
PY
printf 'name: big\nmodel: big.xml\nobservation:\n  qpos: all\n  qvel: all\nreward:\n  - {term: alive, healthy: 1.0}\n' > big.yaml
refused_clean "model: .*big.xml has nq = 20000, nv = 17143, nu = 1; at most 10000 each" --task big.yaml --steps 400
cases=$((cases + 1))
output=$(timeout 60 "$rollout" --task big.yaml --episodes 1 2>&1)
status=$?
[ "$status" -eq 2 ] && grep -q "at most 10000 each" <<<"$output" && echo "ok: rollout of the 20,000-entry model refused at once" ||
  fail "rollout of the 20,000-entry model: exit $status: $output"

echo "$cases cases, $failures failure(s)"
[ "$failures" -eq 0 ]
