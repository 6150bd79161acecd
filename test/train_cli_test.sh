#!/usr/bin/env bash
# The train tool: bad input (exit 2, naming the option), determinism of the results files, and a
# run killed with SIGKILL that resumes from its checkpoint to a complete, consistent folder,
# whose closing line names the whole run's best evaluation.
set -u
train=$1
data=$2  # test/data
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
source "$(dirname "$0")/results_files.sh"


"$train" --help | grep -q -- "--resume" || fail "--help does not explain --resume"

# --describe: JSON with the registries; every error below lists the registered names it gives.
"$train" --describe > "$work/describe.json" || fail "--describe failed"
registered() {  # registered KEY [FIRST]: the names of a registry, comma-separated, FIRST ahead
  python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); print(", ".join(sys.argv[3:] + [e["name"] for e in d[sys.argv[2]]]))' \
    "$work/describe.json" "$@"
}
tasks=$(registered tasks) && algorithms=$(registered algorithms) && stages=$(registered stages mdp) ||
  fail "--describe is not JSON with tasks, algorithms and stages"
python3 - "$work/describe.json" <<'PY' || fail "--describe lacks an option's type, algorithms or an algorithm's defaults"
import json, sys
d = json.load(open(sys.argv[1]))
options = {o["name"]: o for o in d["options"]}
for a in d["algorithms"]:
    assert set(a["defaults"]) == set(a["options"]), a["name"]
    for name in a["options"]:
        assert a["name"] in options[name]["algorithms"], (a["name"], name)
assert {o["type"] for o in d["options"]} <= {"string", "integer", "real", "boolean", "integer list"}
assert d["algorithms"][[a["name"] for a in d["algorithms"]].index("mtd3")]["defaults"]["n"] == 5
PY
expect_refused "--out: required" --task hopper
# --check: the options checked as a run would check them; nothing written, exit 0 or 2.
(cd "$work" && "$train" --task walker2d --variant rn --algo mtd3 --set record_every=10 --check >/dev/null) ||
  fail "--check refused good options"
[ -z "$(ls -A "$work" | grep -v describe.json)" ] || fail "--check wrote into the working directory: $(ls "$work")"
expect_refused "act_noise: does not apply to algorithm 'ppo'" --algo ppo --set act_noise=0.1 --check
expect_refused "record_every: must be >= 0" --set record_every=-1 --check
expect_refused "variant: unknown stage 'xyz'" --variant "rv+xyz" --check
expect_refused "pi_lr: must be a finite decimal number \(such as 0.1 or 1e-4\), got '.inf'" --set pi_lr=.inf --check
# --check-each: many runs checked by one process, each verdict the one its own --check gives.
each=("--task walker2d --variant rn --algo mtd3 --set record_every=10"
      "--algo ppo --set act_noise=0.1"
      "--variant rv+xyz"
      "--n 0"
      "--task hopper --observer stack:0")
for args in "${each[@]}"; do
  /usr/bin/python3 -c 'import json, sys; print(json.dumps(sys.argv[1:]))' $args
done > "$work/runs.jsonl"
echo >> "$work/runs.jsonl"  # a blank line: skipped
(cd "$work" && "$train" --check-each runs.jsonl > each.yaml) || fail "--check-each exited $?"
verdicts=$(/usr/bin/python3 -c 'import sys, yaml; [print(e["line"], e["ok"], e["message"]) for e in yaml.safe_load(open(sys.argv[1]))]' "$work/each.yaml")
[ "$(wc -l <<<"$verdicts")" -eq ${#each[@]} ] || fail "--check-each: ${#each[@]} runs, verdicts: $verdicts"
line=0
for args in "${each[@]}"; do
  line=$((line + 1))
  alone=$("$train" $args --check 2>&1 | head -n 1)
  alone=${alone#error: }
  [ "$(sed -n "${line}p" <<<"$verdicts")" = "$line $([ "$line" -eq 1 ] && echo True || echo False) $alone" ] ||
    fail "--check-each line $line: '$(sed -n "${line}p" <<<"$verdicts")', its --check alone: '$alone'"
done
rm "$work/runs.jsonl" "$work/each.yaml"
echo '{"task": "hopper"}' > "$work/bad.jsonl"
expect_refused "--check-each: .*/bad.jsonl line 1: expected a JSON array of a train command's arguments" \
  --check-each "$work/bad.jsonl"
expect_refused "--check-each: given with --task; the runs' options are in the file: give it alone" \
  --check-each "$work/bad.jsonl" --task hopper
echo '["--task", "hopper", ["--seed", "1"]]' > "$work/bad.jsonl"
expect_refused "--check-each: .*/bad.jsonl line 1: argument 3 is not a string \(each argument is one\)" \
  --check-each "$work/bad.jsonl"
rm "$work/bad.jsonl"
# A bad --checkpoint-every is refused before the results folder is written.
expect_refused "checkpoint-every: must be 0 \(every evaluation\) or a multiple of eval_every \(4000\), got 3" \
  --checkpoint-every 3 --out "$work/checkpoint_every"
[ ! -e "$work/checkpoint_every" ] || fail "--checkpoint-every 3 left $work/checkpoint_every behind"
expect_refused "algo: unknown algorithm 'ddpg' \(allowed: $algorithms\)" --algo ddpg --out "$work/x"
expect_refused "variant: unknown stage 'xyz' \(allowed: $stages\)" --variant "rv+xyz" --out "$work/x"
observers=$(registered observers none) || fail "--describe has no observers"
expect_refused "observer: unknown stage 'median' \(allowed: $observers\)" --observer median --out "$work/x"
expect_refused "stack:k must be an integer in \[1, 100\], got 0" --observer stack:0 --out "$work/x"
expect_refused "ema:alpha must be in \(0, 1\], got 1.5" --observer ema:alpha=1.5 --out "$work/x"
expect_refused "observer: unknown stage 'rn'" --set observer=rn --out "$work/x"
expect_refused "reward: bad window in 'avg\(5\)'" --reward "avg(5)" --out "$work/x"
expect_refused "n: must be an integer >= 1, got '0'" --algo mtd3 --n 0 --out "$work/x"
expect_refused "n: must be >= 1, got 0" --algo mtd3 --set n=0 --out "$work/x"
expect_refused "history: must be >= 1" --algo lstm_td3 --set history=0 --out "$work/x"
expect_refused "act_noise: does not apply to algorithm 'sac'" --algo sac --set act_noise=0.1 --out "$work/x"
expect_refused "task: unknown task" --task swimmer --out "$work/x"
expect_refused "out: no run to resume" --out "$work/nothing" --resume
expect_refused "task: unknown task 'swimmer' \(allowed: $tasks\)" --task swimmer --out "$work/x"
expect_refused "variant: 'rv\+' has an empty stage \(allowed: $stages, joined" --variant "rv+" --out "$work/x"
expect_refused "variant: 'rv\+\+rn' has an empty stage" --variant "rv++rn" --out "$work/x"
expect_refused "variant: empty \(allowed: mdp" --variant "" --out "$work/x"
expect_refused "variant: expected key=value after ':' in 'rn:'" --variant "rn:" --out "$work/x"
printf 'variant: rn\nstages: [{stage: rv}]\n' > "$work/both.yaml"
expect_refused "variant: YAML file .* has both 'variant' and 'stages'" --variant "$work/both.yaml" --out "$work/x"
expect_refused "seed: must be an integer in \[0, 2\^64 - 1 = 18446744073709551615\], got '-1'" --seed=-1 --out "$work/x"
expect_refused "seed: must be an integer in \[0, 2\^64 - 1 = 18446744073709551615\], got '18446744073709551616'" \
  --seed 18446744073709551616 --out "$work/x"
expect_refused "variant: rn:sigma is given twice in 'rn:sigma=0.1,sigma=0.2'" --variant "rn:sigma=0.1,sigma=0.2" --out "$work/x"
expect_refused "dly:k must be an integer in \[0, 1000\], got 1000000000" --variant "dly:k=1000000000" --out "$work/x"
expect_refused "reward: bad window in 'avg:2000000000' .*N an integer in \[1, 1000\]" --reward avg:2000000000 --out "$work/x"
echo 'rn' > "$work/scalar.yaml"
expect_refused "variant: YAML file .*scalar.yaml' must be a map .*, not a scalar" --variant "$work/scalar.yaml" --out "$work/x"
printf 'stages: [{stage: rn, sigma: [1, 2]}]\n' > "$work/list_value.yaml"
expect_refused "variant: rn:sigma must be a number, got \[1, 2\]" --variant "$work/list_value.yaml" --out "$work/x"
printf 'stages: [{stage: [rn]}]\n' > "$work/list_stage.yaml"
expect_refused "variant: a stage's 'stage' must be a name such as rn, got \[rn\]" --variant "$work/list_stage.yaml" --out "$work/x"
mkdir "$work/folder.yaml"
expect_refused "variant: '.*folder.yaml' is a folder, not a YAML file" --variant "$work/folder.yaml" --out "$work/x"
expect_refused "config: .*folder.yaml is a folder, not a YAML file" --config "$work/folder.yaml" --out "$work/x"
expect_refused "steps: must be an integer >= 1, got '0'" --steps 0 --out "$work/x"
expect_refused "hidden: every layer needs at least 1 unit, got \[0\]" --set "hidden=[0]" --out "$work/x"
expect_refused "pi_lr: must be > 0, got -1" --set pi_lr=-1 --out "$work/x"
expect_refused "lr: must be > 0, got 0" --algo sac --set lr=0 --out "$work/x"
expect_refused "replay_size: 100000000000 transitions need [0-9.]+ GiB, more than this machine's" \
  --set replay_size=100000000000 --out "$work/x"
[ -e "$work/x" ] && fail "a results folder was created for bad input"
touch "$work/a_file"
expect_refused "out: .*/a_file is a file, not a results folder" --task inverted_pendulum --steps 10 --out "$work/a_file"
expect_refused "out: cannot create /proc/pomdp_rl_nowhere/run" --task inverted_pendulum --steps 10 \
  --out /proc/pomdp_rl_nowhere/run

# Options from a YAML file under config/, flags overriding it.
"$train" --config "$(dirname "$0")/../config/train/inverted_pendulum_smoke.yaml" --steps 600 --set eval_every=300 \
  --quiet --out "$work/yaml" || fail "a run from config/train/inverted_pendulum_smoke.yaml failed"
grep -q "^steps: 600$" "$work/yaml/config.yaml" || fail "--steps did not override the YAML file"
grep -q "^start_steps: 1000$" "$work/yaml/config.yaml" || fail "the YAML file's start_steps was not used"

common=(--task inverted_pendulum --algo td3 --steps 3000 --seed 3 --set start_steps=500 --set eval_every=500 --quiet)
"$train" "${common[@]}" --out "$work/a" || fail "run a failed"
"$train" "${common[@]}" --out "$work/b" || fail "run b failed"
for f in progress.csv episodes.csv; do
  cmp -s <(strip_wall "$work/a/$f") <(strip_wall "$work/b/$f") || fail "$f differs between two runs of one seed"
done
[ "$(wc -l < "$work/a/progress.csv")" -eq 7 ] || fail "expected 6 evaluations in progress.csv"
[ -f "$work/a/COMPLETE" ] || fail "a finished run is not marked COMPLETE"
expect_refused "out: .* already holds a run" "${common[@]}" --out "$work/a"

# A results folder's config.yaml reruns its run, for every algorithm: the same files again.
for algo in ${algorithms//,/}; do
  case $algo in
    ppo*) extra=(--set steps_per_epoch=150) ;;
    *) extra=(--set start_steps=100 --set update_after=100) ;;
  esac
  "$train" --task inverted_pendulum --algo $algo --steps 300 --set eval_every=150 --set eval_episodes=1 "${extra[@]}" \
    --quiet --out "$work/rerun_$algo" || fail "the $algo run to rerun failed"
  "$train" --config "$work/rerun_$algo/config.yaml" --quiet --out "$work/rerun_${algo}_again" ||
    fail "train --config RUN/config.yaml failed for $algo"
  for f in progress.csv episodes.csv; do
    cmp -s <(strip_wall "$work/rerun_$algo/$f") <(strip_wall "$work/rerun_${algo}_again/$f") ||
      fail "$algo: the rerun from config.yaml wrote another $f"
  done
done
sed 's/^format_version: .*/format_version: 1/' "$work/rerun_td3/config.yaml" > "$work/old_config.yaml"
expect_refused "format_version: .*old_config.yaml has version 1, this build reads" --config "$work/old_config.yaml" \
  --out "$work/x"

# A second writer on a results folder is refused while the first runs, naming its process.
"$train" --task inverted_pendulum --algo td3 --steps 100000 --quiet --out "$work/busy" &
busy=$!
for _ in $(seq 200); do [ -s "$work/busy/.lock" ] && break; sleep 0.05; done
expect_refused "out: .*/busy is being written by another run \(process $busy holds its lock\)" --out "$work/busy" --resume
kill -9 "$busy" 2>/dev/null
wait "$busy" 2>/dev/null

# Kill a run after its second checkpoint, then resume it: it writes the uninterrupted run's
# files (a's), even with a row cut off at the end of episodes.csv by the kill.
wait_for_checkpoint() {  # wait_for_checkpoint FOLDER: until it holds a checkpoint of step 1000 or later
  for _ in $(seq 600); do
    grep -qE "^step: [1-9][0-9]{3}$" "$1/checkpoint/trainer_state.yaml" 2>/dev/null && return
    sleep 0.05
  done
}
same_as_uninterrupted() {  # same_as_uninterrupted FOLDER WHAT: its results files equal run a's
  for f in progress.csv episodes.csv; do
    cmp -s <(strip_wall "$work/a/$f") <(strip_wall "$1/$f") || fail "$2: the resumed run's $f differs from the uninterrupted run's"
  done
}
"$train" "${common[@]}" --out "$work/c" &
pid=$!
wait_for_checkpoint "$work/c"
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
[ -f "$work/c/COMPLETE" ] && fail "a killed run looks complete"
expect_refused "seed: the run in" --out "$work/c" --resume --seed 4
printf '1' >> "$work/c/episodes.csv"  # the first digits of a row the kill cut off
"$train" --out "$work/c" --resume --quiet || fail "resume failed"
[ -f "$work/c/COMPLETE" ] || fail "the resumed run is not marked COMPLETE"
steps=$(cut -d, -f1 "$work/c/progress.csv" | tail -n +2 | tr '\n' ' ')
[ "$steps" = "500 1000 1500 2000 2500 3000 " ] || fail "resumed progress.csv has evaluation steps '$steps'"
sort -t, -k1,1n -c <(tail -n +2 "$work/c/episodes.csv") 2>/dev/null || fail "episodes.csv is out of order"
dupes=$(tail -n +2 "$work/c/episodes.csv" | cut -d, -f2 | sort | uniq -d | wc -l)
[ "$dupes" -eq 0 ] || fail "episodes.csv repeats episodes after the resume"
same_as_uninterrupted "$work/c" "SIGKILL"
# The closing line covers the whole run, the evaluations before a resume too: resumed at its last
# checkpoint, the run trains nothing more and still names progress.csv's best and last.
closing=$("$train" --out "$work/c" --resume | grep '^done:')
expected=$(python3 -c 'import csv, sys; r = [float(x["eval_return_mean"]) for x in csv.DictReader(open(sys.argv[1]))]; print("done: best evaluation %g, last %g" % (max(r), r[-1]))' "$work/c/progress.csv")
[ "${closing%%;*}" = "$expected" ] || fail "after a resume the closing line is '$closing', progress.csv gives '$expected'"
same_as_uninterrupted "$work/c" "resumed when complete"

# A checkpoint that lost its trainer_state.yaml is refused by name, and nothing is cut.
"$train" "${common[@]}" --out "$work/lost_state" &
pid=$!
wait_for_checkpoint "$work/lost_state"
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
rm "$work/lost_state/checkpoint/trainer_state.yaml"
cp "$work/lost_state/progress.csv" "$work/lost_state.progress.csv"
expect_refused "checkpoint: .*/lost_state/checkpoint/trainer_state.yaml is missing \(its manifest lists it, [0-9]+ bytes\); the folder is left as it was" \
  --out "$work/lost_state" --resume
cmp -s "$work/lost_state/progress.csv" "$work/lost_state.progress.csv" || fail "a refused resume changed progress.csv"

# SIGUSR1 or SIGTERM (Slurm's warning before a time limit, a preemption): a checkpoint at the next
# step and exit 75; the resumed run writes the uninterrupted run's files.
for sig in USR1 TERM; do
  "$train" "${common[@]}" --out "$work/signalled_$sig" &
  pid=$!
  wait_for_checkpoint "$work/signalled_$sig"
  kill -$sig "$pid"
  wait "$pid"
  status=$?
  [ "$status" -eq 75 ] || fail "SIG$sig: exit $status, expected 75"
  [ -f "$work/signalled_$sig/COMPLETE" ] && fail "SIG$sig: a stopped run looks complete"
  "$train" --out "$work/signalled_$sig" --resume --quiet || fail "SIG$sig: resume failed"
  same_as_uninterrupted "$work/signalled_$sig" "SIG$sig"
done

# A checkpoint of an older format (checkpoint format 2, its state stored by position, without a
# manifest; written before the update passes were written out and stopped by SIGUSR1 at step
# 550) is refused by name, and the folder is left as it was. Its run's config still reruns: TD3's passes are
# autograd's, bit for bit, so the rerun writes the very files the old build's uninterrupted run wrote.
for algo in td3 sac; do
  cp -r "$data/format2_checkpoint/$algo" "$work/format2_$algo"
  expect_refused "checkpoint: .*/format2_$algo/checkpoint has no manifest.yaml .*written by a build before checkpoint manifests; the folder is left as it was" \
    --out "$work/format2_$algo" --resume
  diff -r --exclude=.lock "$data/format2_checkpoint/$algo" "$work/format2_$algo" > /dev/null ||
    fail "$algo: a refused checkpoint's folder was changed"
done
"$train" --config "$data/format2_checkpoint/td3/config.yaml" --out "$work/format2_td3_rerun" --quiet ||
  fail "td3: the format 2 run's config.yaml did not rerun"
for f in progress.csv episodes.csv; do
  cmp -s <(strip_wall "$data/format2_checkpoint/td3_uninterrupted_$f") <(strip_wall "$work/format2_td3_rerun/$f") ||
    fail "td3: the rerun of the format 2 run wrote another $f than the old build's uninterrupted run"
done

echo "$failures failure(s)"
[ "$failures" -eq 0 ]
