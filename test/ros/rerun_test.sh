#!/usr/bin/env bash
# Nothing a refused command can touch: the demo's experiment command (shortened) run again on its
# finished run, an experiment into a folder the train tool made, and experiment.launch itself
# (roslaunch, without the wrapper's checks) on the finished run: each refused with exit 2 (the
# launch: its logger refuses), and every file of the folder, run.bag included, byte for byte as
# it was. Two plays of one run without out:= record into two folders of their own; a play into
# a folder that holds a bag is refused, the bag unchanged.
# Usage: rerun_test.sh DEVEL_SETUP
export PATH=/usr/bin:$PATH
source "$1"
set -u
bin=$(cd "$(dirname "$1")" && pwd)/lib/pomdp_rl
work=$(mktemp -d)
source "$(dirname "$0")/ros_shell.sh"
export HOME=$work/home
mkdir -p "$HOME"
private_roscore 12200
mkdir "$work/user" && cd "$work/user" || exit 1
failures=0
cases=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
ok() { echo "ok: $*"; }

# The demo's command, shortened (steps and evaluations).
demo=(task:=hopper variant:=rn algo:=mtd3 n:=5 seed:=0 steps:=600
      'options:={start_steps: 100, update_after: 100, eval_every: 300, eval_episodes: 1}' out:=runs/g)
timeout 300 rosrun pomdp_rl experiment "${demo[@]}" >first.log 2>&1 || fail "the first experiment failed: $(tail -n 5 first.log)"
[ -f runs/g/COMPLETE ] && [ -s runs/g/run.bag ] || fail "the first experiment left no COMPLETE run with a bag"
before=$(folder_state runs/g)
bag_bytes=$(stat -c %s runs/g/run.bag)

cases=$((cases + 1))
timeout 120 rosrun pomdp_rl experiment "${demo[@]}" >again.log 2>&1
status=$?
if [ "$status" -eq 2 ] && grep -q "already holds a run" again.log && [ "$(folder_state runs/g)" = "$before" ]; then
  ok "the demo's command again on its finished run: exit 2, every file unchanged (run.bag $bag_bytes bytes)"
else
  fail "the demo's command again: exit $status, files changed: $([ "$(folder_state runs/g)" = "$before" ] && echo no || echo yes)," \
    "run.bag $(stat -c %s runs/g/run.bag) bytes (was $bag_bytes): $(grep experiment: again.log)"
fi

cases=$((cases + 1))
timeout 120 roslaunch pomdp_rl experiment.launch "${demo[@]}" >launch.log 2>&1
if grep -q "logger: cannot record to .*run.bag': it exists already" launch.log && [ "$(folder_state runs/g)" = "$before" ]; then
  ok "experiment.launch itself on the finished run: its logger refuses the bag, every file unchanged"
else
  fail "experiment.launch on the finished run: files changed: $([ "$(folder_state runs/g)" = "$before" ] && echo no || echo yes):" \
    "$(grep -E 'logger|agent' launch.log | head -n 3)"
fi

"$bin/train" --task hopper --algo td3 --steps 300 --set eval_every=300 --set eval_episodes=1 --set start_steps=100 \
  --set update_after=100 --quiet --out runs/t || fail "the train run failed"
trained=$(folder_state runs/t)
cases=$((cases + 1))
timeout 120 rosrun pomdp_rl experiment task:=hopper algo:=td3 steps:=300 out:=runs/t >t.log 2>&1
status=$?
[ "$status" -eq 2 ] && [ "$(folder_state runs/t)" = "$trained" ] && [ ! -e runs/t/run.bag ] &&
  ok "an experiment into a folder train made: exit 2, no run.bag, every file unchanged" ||
  fail "an experiment into a train folder: exit $status, $(ls runs/t | tr '\n' ' '): $(grep experiment: t.log)"

# Plays: each into a folder of its own, named after the run.
for k in 0 1; do
  cases=$((cases + 1))
  timeout 120 rosrun pomdp_rl experiment mode:=play checkpoint:=runs/g episodes:=1 >play$k.log 2>&1
  status=$?
  [ "$status" -eq 0 ] && [ -s "$HOME/pomdp_rl_runs/play_g_$k/run.bag" ] &&
    ok "play $k of runs/g recorded into ~/pomdp_rl_runs/play_g_$k" ||
    fail "play $k: exit $status, $(ls "$HOME/pomdp_rl_runs" 2>&1 | tr '\n' ' '): $(tail -n 3 play$k.log)"
done
played=$(folder_state "$HOME/pomdp_rl_runs/play_g_0")
cases=$((cases + 1))
timeout 120 rosrun pomdp_rl experiment mode:=play checkpoint:=runs/g episodes:=1 out:="$HOME/pomdp_rl_runs/play_g_0" \
  >play_again.log 2>&1
status=$?
[ "$status" -eq 2 ] && grep -q "run.bag exists already" play_again.log && [ "$(folder_state "$HOME/pomdp_rl_runs/play_g_0")" = "$played" ] &&
  ok "a play into a folder that holds a bag: exit 2, the bag unchanged" ||
  fail "a play into play_g_0 again: exit $status: $(grep experiment: play_again.log)"
[ "$(folder_state runs/g)" = "$before" ] || fail "the plays changed the played run's folder"

echo "$cases cases, $failures failure(s)"
[ "$failures" -eq 0 ]
