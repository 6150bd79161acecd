#!/usr/bin/env bash
# The install space as a user gets it (catkin_make install): installed from the build folder into
# a folder of its own (staged, nothing written outside it), then moved elsewhere, and run from its setup.bash alone (no devel space, no
# source tree on any path): the tools, scripts and launch files are there, the programs read the
# installed models, and the demo's experiment completes from a folder of the user's own.
# Usage: install_space_test.sh BUILD_DIR
set -u
build=$1
work=$(mktemp -d)
trap 'kill $core 2>/dev/null; wait $core 2>/dev/null; rm -rf "$work"' EXIT
core=""
failures=0
cases=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok: $*"; }

# Staged with DESTDIR: catkin installs its setup files to the configured prefix's absolute path,
# which --prefix would not move.
configured=$(sed -n 's/^CMAKE_INSTALL_PREFIX:PATH=//p' "$build/CMakeCache.txt")
DESTDIR="$work/stage" cmake --install "$build" >"$work/install.log" 2>&1 && [ -f "$work/stage$configured/setup.bash" ] ||
  { echo "FAIL: cmake --install: $(tail -n 5 "$work/install.log")"; exit 1; }
# An install space is relocatable: what it needs is found from where it is.
mv "$work/stage$configured" "$work/install"
prefix=$work/install

# Everything below runs with the install space's environment alone.
installed() {
  env -i HOME="$work" PATH=/usr/bin:/bin ROS_HOME="$work/ros_home" ROS_MASTER_URI="http://localhost:$port" \
    bash -c 'source "$0/setup.bash" && cd "$1" && shift 2 && "$@"' "$prefix" "$work/user" x "$@"
}
port=$((11900 + RANDOM % 300))
mkdir "$work/user"

cases=$((cases + 1))
found=$(installed rospack find pomdp_rl 2>&1)
[ "$found" = "$prefix/share/pomdp_rl" ] && ok "rospack finds the installed package" ||
  fail "rospack find pomdp_rl: $found (expected $prefix/share/pomdp_rl)"

for tool in train play rollout export urdf sim_node agent_node manager experiment replay watch sweep report \
            diagnose coverage; do
  cases=$((cases + 1))
  path=$(installed bash -c 'ls "$(catkin_find --libexec pomdp_rl 2>/dev/null)/$0" "$(rospack find pomdp_rl)/scripts/$0" \
    2>/dev/null | head -n 1' "$tool")
  help=$(installed rosrun pomdp_rl "$tool" --help 2>&1 | head -n 3)
  [ -n "$path" ] && [[ $path == "$prefix"/* ]] && grep -qi "usage" <<<"$help" && ok "rosrun pomdp_rl $tool: $path" ||
    fail "rosrun pomdp_rl $tool: '${path}': $help"
done

cases=$((cases + 1))
models=$(installed rosrun pomdp_rl train --describe 2>&1 | grep -o '"model": *"[^"]*"' | sed 's/.*: *"//; s/"$//' | sort -u)
outside=$(grep -v "^$prefix/share/pomdp_rl/models/" <<<"$models")
[ -n "$models" ] && [ -z "$outside" ] && ok "train reads the installed models ($(wc -l <<<"$models") tasks)" ||
  fail "train --describe's models: ${models:-none}"

cases=$((cases + 1))
urdf=$(installed rosrun pomdp_rl urdf --task hopper 2>&1)
grep -q '<robot name="hopper"' <<<"$urdf" && grep -q '<joint name="thigh_joint"' <<<"$urdf" &&
  ok "rosrun pomdp_rl urdf --task hopper" || fail "rosrun pomdp_rl urdf --task hopper: $(head -n 3 <<<"$urdf")"

# The demo's experiment, shortened, on a roscore of the install space's own.
installed roscore -p "$port" >"$work/roscore.log" 2>&1 &
core=$!
for _ in $(seq 100); do installed rostopic list >/dev/null 2>&1 && break; sleep 0.2; done
cases=$((cases + 1))
timeout 300 env -i HOME="$work" PATH=/usr/bin:/bin ROS_HOME="$work/ros_home" ROS_MASTER_URI="http://localhost:$port" \
  bash -c 'source "$0/setup.bash" && cd "$1" && rosrun pomdp_rl experiment task:=hopper variant:=rn algo:=mtd3 n:=5 \
  steps:=300 out:=runs/installed "options:={start_steps: 100, update_after: 100, eval_every: 300, eval_episodes: 1}"' \
  "$prefix" "$work/user" >"$work/experiment.log" 2>&1
status=$?
[ "$status" -eq 0 ] && [ -f "$work/user/runs/installed/COMPLETE" ] && [ -f "$work/user/runs/installed/run.bag" ] &&
  ok "the demo's experiment from the install space completes in the user's folder" ||
  fail "experiment from the install space: exit $status, $(ls "$work/user/runs/installed" 2>&1 | tr '\n' ' ')," \
    "$(grep -E 'ERROR|FATAL|^experiment' "$work/experiment.log" | head -n 5)"

echo "$((cases - failures)) of $cases install-space cases passed"
[ "$failures" -eq 0 ]
