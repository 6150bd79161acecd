#!/usr/bin/env bash
# The train tool: bad input (exit 2, naming the option), determinism of the results files, and a
# run killed with SIGKILL that resumes from its checkpoint to a complete, consistent folder.
set -u
train=$1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

expect_error() {  # expect_error PATTERN ARGS...: exit code 2 and a message matching PATTERN
  local pattern=$1
  shift
  local output status
  output=$("$train" "$@" 2>&1)
  status=$?
  if [ "$status" -ne 2 ] || ! grep -qE -- "$pattern" <<<"$output"; then
    fail "train $* -> exit $status, output: $output (expected exit 2 and: $pattern)"
  else
    echo "ok: train $*"
  fi
}

"$train" --help | grep -q -- "--resume" || fail "--help does not explain --resume"
expect_error "algo: unknown algorithm 'ddpg'" --algo ddpg --out "$work/x"
expect_error "n: must be >= 1, got 0" --algo mtd3 --n 0 --out "$work/x"
expect_error "history: must be >= 1" --algo lstm_td3 --set history=0 --out "$work/x"
expect_error "act_noise: does not apply to algorithm 'sac'" --algo sac --set act_noise=0.1 --out "$work/x"
expect_error "task: unknown task" --task humanoid --out "$work/x"
expect_error "out: no run to resume" --out "$work/nothing" --resume
[ -e "$work/x" ] && fail "a results folder was created for bad input"

# Options from a YAML file under config/, flags overriding it.
"$train" --config "$(dirname "$0")/../config/train/inverted_pendulum_smoke.yaml" --steps 600 --set eval_every=300 \
  --quiet --out "$work/yaml" || fail "a run from config/train/inverted_pendulum_smoke.yaml failed"
grep -q "^steps: 600$" "$work/yaml/config.yaml" || fail "--steps did not override the YAML file"
grep -q "^start_steps: 1000$" "$work/yaml/config.yaml" || fail "the YAML file's start_steps was not used"

common=(--task inverted_pendulum --algo td3 --steps 3000 --seed 3 --set start_steps=500 --set eval_every=500 --quiet)
"$train" "${common[@]}" --out "$work/a" || fail "run a failed"
"$train" "${common[@]}" --out "$work/b" || fail "run b failed"
strip_wall() {  # drops the columns whose names start with wall_
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) keep[i] = $i !~ /^wall_/ }
           { line = ""; for (i = 1; i <= NF; i++) if (keep[i]) line = line $i ","; print line }' "$1"
}
for f in progress.csv episodes.csv; do
  cmp -s <(strip_wall "$work/a/$f") <(strip_wall "$work/b/$f") || fail "$f differs between two runs of one seed"
done
[ "$(wc -l < "$work/a/progress.csv")" -eq 7 ] || fail "expected 6 evaluations in progress.csv"
[ -f "$work/a/COMPLETE" ] || fail "a finished run is not marked COMPLETE"
expect_error "out: .* already holds a run" "${common[@]}" --out "$work/a"

# Kill a run after its second checkpoint, then resume it.
"$train" "${common[@]}" --out "$work/c" &
pid=$!
for _ in $(seq 600); do
  grep -qE "^step: (1[0-9]{3}|[2-9][0-9]{3})$" "$work/c/checkpoint/trainer_state.yaml" 2>/dev/null && break
  sleep 0.05
done
kill -9 "$pid" 2>/dev/null
wait "$pid" 2>/dev/null
[ -f "$work/c/COMPLETE" ] && fail "a killed run looks complete"
expect_error "seed: the run in" --out "$work/c" --resume --seed 4
"$train" --out "$work/c" --resume --quiet || fail "resume failed"
[ -f "$work/c/COMPLETE" ] || fail "the resumed run is not marked COMPLETE"
steps=$(cut -d, -f1 "$work/c/progress.csv" | tail -n +2 | tr '\n' ' ')
[ "$steps" = "500 1000 1500 2000 2500 3000 " ] || fail "resumed progress.csv has evaluation steps '$steps'"
sort -t, -k1,1n -c <(tail -n +2 "$work/c/episodes.csv") 2>/dev/null || fail "episodes.csv is out of order"
dupes=$(tail -n +2 "$work/c/episodes.csv" | cut -d, -f2 | sort | uniq -d | wc -l)
[ "$dupes" -eq 0 ] || fail "episodes.csv repeats episodes after the resume"

echo "$failures failure(s)"
[ "$failures" -eq 0 ]
