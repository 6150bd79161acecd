#!/usr/bin/env bash
# A run folder is one sealed whole, tried as a hostile user would (the train tool, TD3 on Hopper
# P-RN, a few hundred steps):
# - provenance.yaml names the build the tool was built from (the source tree's commit);
# - config.yaml edited (the seed, the algorithm, an exploration setting), another run's
#   checkpoint copied in, a table deleted, shortened or altered: the resume is refused naming
#   the field or the file (exit 2), by --check --resume too, and the folder is left byte for byte;
# - a variant file is kept by content: editing or deleting it after the start changes nothing;
# - duplicate keys in every YAML the tool reads, a setting given twice, numbers padded, in hex
#   or not finite, from the command line, --config, --set, a variant file and a model's options;
# - --out / , a folder of a user's files, a stray COMPLETE: refused, nothing written;
# - .lock deleted mid-run admits no second writer; the folder deleted or moved mid-run stops
#   the run with exit 1, never 0.
# Usage: sealed_run_test.sh TRAIN PLAY SOURCE_DIR
set -u
train=$1
play=$2
source_dir=$3
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work" || exit 1
failures=0
cases=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }
source "$source_dir/test/results_files.sh"

run=(--task hopper --algo td3 --steps 600 --set eval_every=200 --set eval_episodes=1 --set start_steps=100
     --set update_after=100 --quiet)

resume_refused() {  # resume_refused FOLDER PATTERN WHAT: --check --resume and --resume refused, folder unchanged
  cp -a "$1" before
  expect_refused "$2" --out "$1" --resume --check
  expect_refused "$2" --out "$1" --resume --quiet
  diff -r before "$1" >/dev/null || fail "$3: the refused resume changed the folder (.lock included)"
  rm -rf before
}

# The uninterrupted run, and one stopped at its step-400 checkpoint (its last rows cut as a kill would).
"$train" "${run[@]}" --variant rn --seed 21 --out whole || fail "the uninterrupted run failed"
"$train" "${run[@]}" --variant rn --seed 22 --out other || fail "the second run failed"
# A run stopped after its last checkpoint: the whole run without COMPLETE. Its resume checks
# everything a resume mid-run checks.
mk() { rm -rf "$1"; cp -a whole "$1"; rm "$1/COMPLETE"; }

# --- provenance: the build this tool was built from ---
cases=$((cases + 1))
recorded=$(sed -n '/^build:/,/^[a-z]/s/^  commit: //p' whole/provenance.yaml)
described=$("$train" --describe | python3 -c 'import json, sys; print(json.load(sys.stdin)["build"]["commit"])')
# The build's commit: the tool's own, and one of the source tree's history (HEAD or before it: a
# commit of results only, made after the build, moves HEAD on without changing the build).
if [ "$recorded" != "$described" ] || ! git -C "$source_dir" merge-base --is-ancestor "$recorded" HEAD 2>/dev/null; then
  fail "provenance.yaml records commit '$recorded'; the tool says '$described', the source tree is at" \
    "$(git -C "$source_dir" rev-parse HEAD 2>/dev/null)"
else
  echo "ok: provenance.yaml records the build's commit $recorded"
fi
for key in run_id results_format checkpoint_format mujoco libtorch blas cpu command started_utc; do
  grep -qE "^ *$key:" whole/provenance.yaml || fail "provenance.yaml has no $key"
done
grep -q "variant: rn:sigma=0.1" whole/provenance.yaml || fail "provenance.yaml does not resolve rn to rn:sigma=0.1"

# --- the checkpoint binds its run ---
mk e; sed -i 's/^seed: 21/seed: 99/' e/config.yaml
resume_refused e "seed: the run's checkpoint .* was written with 21, the run's settings now give 99" "seed edited"
mk e; sed -i 's/^algo: td3/algo: mtd3/; s/^n: 1$/n: 5/' e/config.yaml
resume_refused e "algo: the run's checkpoint .* written with td3" "algo and n edited"
mk e; sed -i 's/^act_noise: .*/act_noise: 0.3/' e/config.yaml
resume_refused e "act_noise: the run's checkpoint .* written with 0.1, the run's settings now give 0.3" "act_noise edited"
mk e; rm -rf e/checkpoint; cp -a other/checkpoint e/
resume_refused e "checkpoint: .* belongs to run [0-9a-f]+, the run of this folder is" "another run's checkpoint"
mk e; rm e/provenance.yaml
resume_refused e "provenance.yaml: .* is missing" "provenance.yaml deleted"

# --- the tables against the checkpoint ---
for table in progress episodes; do
  mk e; rm e/$table.csv
  resume_refused e "$table.csv: .* is missing; the checkpoint vouches for its first" "$table.csv deleted"
  mk e; sed -i '2d' e/$table.csv
  resume_refused e "$table.csv: .* (fewer than the|differs from what the checkpoint vouches for)" "a row of $table.csv deleted"
  mk e; sed -i '2s/^\([0-9]*\),/\1,1/' e/$table.csv
  resume_refused e "$table.csv: .* (differs from what the checkpoint vouches for|holds)" "a row of $table.csv altered"
done
# Rows after the checkpoint (a kill between an evaluation and its checkpoint) are cut, not refused.
mk e; echo "999,1,2,3,4,5,6,7" >> e/episodes.csv
"$train" --out e --resume --quiet || fail "a resume with rows after its checkpoint failed"
for f in progress.csv episodes.csv; do
  cmp -s <(strip_wall whole/$f) <(strip_wall e/$f) || fail "resumed with extra rows: $f differs from the whole run's"
done
# Killed before its first checkpoint (rows written, none vouched for): the resume starts over and
# gives the whole run.
cases=$((cases + 1))
mk e; rm -rf e/checkpoint; head -n 3 whole/episodes.csv > e/episodes.csv; head -n 1 whole/progress.csv > e/progress.csv
if "$train" --out e --resume --quiet; then
  for f in progress.csv episodes.csv; do
    cmp -s <(strip_wall whole/$f) <(strip_wall e/$f) || fail "resumed from no checkpoint: $f differs from the whole run's"
  done
  echo "ok: a run killed before its first checkpoint resumes from the start to the whole run"
else
  fail "a run killed before its first checkpoint does not resume"
fi

# --- settings by content: a variant file ---
printf 'stages:\n  - {stage: rn, sigma: 0.05}\n' > v.yaml
"$train" "${run[@]}" --variant v.yaml --seed 3 --out vf || fail "the run with a variant file failed"
grep -q '^variant: rn:sigma=0.05$' vf/config.yaml || fail "config.yaml does not hold the variant file's stages: $(grep variant vf/config.yaml)"
printf 'stages:\n  - {stage: rn, sigma: 0.5}\n' > v.yaml
rm vf/COMPLETE
cases=$((cases + 1))
"$train" --out vf --resume --quiet && grep -q '^variant: rn:sigma=0.05$' vf/config.yaml &&
  echo "ok: the variant file edited after the start: the run resumes with its own stages" ||
  fail "a resume after the variant file was edited"
expect_refused "variant: the run in vf has rn:sigma=0.05, this config rn:sigma=0.5" "${run[@]}" --variant v.yaml --seed 3 --out vf --resume
rm v.yaml
cases=$((cases + 1))
"$play" vf --episodes 1 >/dev/null 2>&1 && echo "ok: play with the variant file deleted" || fail "play after the variant file was deleted"
printf 'variant: rn\nsgima: 0.5\n' > typo.yaml
expect_refused "variant: YAML file 'typo.yaml': unknown key 'sgima'" "${run[@]}" --variant typo.yaml --out t1

# --- duplicate keys and settings given twice ---
printf 'steps: 600\nsteps: 999999\n' > dup.yaml
expect_refused "config: dup.yaml: key 'steps' is given twice \(lines 1 and 2\)" --config dup.yaml --steps 600 --out t2
printf 'algo: td3\nalgo: sac\n' > dup.yaml
expect_refused "key 'algo' is given twice" --config dup.yaml --out t3
printf 'stages:\n  - {stage: rn, sigma: 0.1, sigma: 0.5}\n' > dup.yaml
expect_refused "variant: dup.yaml: key 'sigma' is given twice" "${run[@]}" --variant dup.yaml --out t4
expect_refused "--set hidden: key 'a' is given twice" "${run[@]}" --variant rn --set 'hidden={a: 1, a: 2}' --out t5
mk e; printf '\nseed: 21\n' >> e/config.yaml
resume_refused e "config: e/config.yaml: key 'seed' is given twice" "a key added twice to config.yaml"
expect_refused "--set task: task is given twice on the command line \(--task and --set task=...\)" "${run[@]}" --variant rn --set task=walker2d --out t6
expect_refused "--set act_noise: act_noise is given twice" "${run[@]}" --variant rn --set act_noise=0.1 --set act_noise=0.2 --out t7
expect_refused "--set hidden: not valid YAML" "${run[@]}" --variant rn --set 'hidden=[256, 256' --out t8

# --- numbers as the tools write them, wherever they come from ---
printf 'act_noise: .inf\n' > inf.yaml
expect_refused "act_noise: must be a finite decimal number.*'.inf'" --config inf.yaml --task hopper --out t9
printf 'steps: nan\n' > overridden.yaml
expect_refused "steps: must be a decimal integer .*got 'nan' \(in overridden.yaml, where the command line overrides it\)" --config overridden.yaml --task hopper --steps 600 --out t9b
expect_refused "act_noise: must be a finite decimal number" "${run[@]}" --variant rn --set act_noise=nan --out t10
expect_refused "variant: dly:k must be a decimal integer \(digits only\), got '0x10'" "${run[@]}" --variant 'dly:k=0x10' --out t11
expect_refused "policy_delay: must be a decimal integer" "${run[@]}" --variant rn --set 'policy_delay=0x10' --out t12
expect_refused "--steps: must be an integer >= 1, got ' 5'" "${run[@]}" --variant rn --steps ' 5' --out t13
expect_refused "--steps: must be an integer >= 1, got '5 '" "${run[@]}" --variant rn --steps '5 ' --out t14
expect_refused "--set act_noise: ' 0.2' has spaces around it; write act_noise=0.2 without them" "${run[@]}" --variant rn --set 'act_noise= 0.2' --out t14a
expect_refused "--set seed: '5 ' has spaces around it" "${run[@]}" --variant rn --set 'seed=5 ' --out t14b
expect_refused "--n: must be an integer >= 1, got '1e3'" "${run[@]}" --variant rn --n 1e3 --out t15
expect_refused "hidden\[0\]: must be a decimal integer.*'1e8'" "${run[@]}" --variant rn --set 'hidden=[1e8, 1e8]' --out t16
expect_refused "hidden: networks of these layer sizes need about .* GiB.*more than this machine's" "${run[@]}" --variant rn --set 'hidden=[100000000, 100000000]' --out t17
sed 's/<option /<option timestep="nan" /; s/timestep="[0-9.]*"//' "$source_dir/models/hopper.xml" > nan.xml
grep -q 'timestep="nan"' nan.xml || sed -i 's|<mujoco model="\([^"]*\)">|<mujoco model="\1"><option timestep="nan"/>|' nan.xml
expect_refused "model_path: 'nan.xml': option timestep must be a finite number > 0" "${run[@]}" --variant rn --set model_path=nan.xml --out t18
for t in t1 t2 t3 t4 t5 t6 t7 t8 t9 t10 t11 t12 t13 t14 t15 t16 t17 t18; do
  [ -e "$t" ] && fail "a refused command left $t behind"
done

# --- only its own folder ---
expect_refused "out: / is the filesystem root" "${run[@]}" --variant rn --out /
mkdir -p user/checkpoint && echo "my notes" > user/progress.csv && echo "mine" > user/checkpoint/mine.txt
cp -a user user.before
expect_refused "out: user is not empty \(checkpoint, progress.csv\)" "${run[@]}" --variant rn --out user
diff -r user.before user >/dev/null || fail "a refused run changed a folder of user files"
mkdir stray && touch stray/COMPLETE
expect_refused "out: stray holds a COMPLETE but no run" "${run[@]}" --variant rn --out stray
[ "$(ls -A stray)" = COMPLETE ] || fail "a refused run wrote into the folder with a stray COMPLETE: $(ls -A stray)"

long=(--task hopper --variant rn --algo td3 --steps 100000 --set eval_every=100 --set eval_episodes=1
      --set start_steps=50 --set update_after=50 --quiet)
wait_for() { for _ in $(seq 300); do [ -e "$1" ] && return 0; sleep 0.05; done; return 1; }

cases=$((cases + 1))
"$train" "${long[@]}" --out L & first=$!
wait_for L/checkpoint && rm -f L/.lock
output=$("$train" "${long[@]}" --out L --resume 2>&1)
status=$?
[ "$status" -eq 2 ] && grep -q "is being written by another run" <<<"$output" &&
  echo "ok: .lock deleted mid-run: the second writer refused" || fail ".lock deleted mid-run: second writer -> exit $status: $output"
kill -TERM $first; wait $first

for what in deleted moved; do
  cases=$((cases + 1))
  "$train" "${long[@]}" --out R 2>"err.$what" & pid=$!
  wait_for R/checkpoint
  if [ $what = deleted ]; then rm -rf R; else mv R R.moved; fi
  wait $pid
  status=$?
  if [ "$status" -eq 1 ] && grep -q "out: R was deleted or moved while the run was writing it" "err.$what" && [ ! -e R ]; then
    echo "ok: the folder $what mid-run: exit 1, $(cut -c1-100 "err.$what")"
  else
    fail "the folder $what mid-run: exit $status, R exists: $([ -e R ] && echo yes || echo no), $(cat "err.$what")"
  fi
  rm -rf R R.moved
done

echo "$cases cases, $failures failure(s)"
[ "$failures" -eq 0 ]
