#!/usr/bin/env bash
# Checkpoints that prove their integrity, and writes that are checked (the train tool), for TD3
# and PPO on Hopper P-RN:
# - every file of a real checkpoint, its manifest included, flipped, cut short or deleted, and a
#   file added to it: the resume, or train --check --resume (what a sweep asks before it starts
#   anything; the cases take turns), is refused naming that file (exit 2), the folder left as it
#   was; the check passes an intact checkpoint of a stopped run, naming its step;
# - a full disk (test/fault/full_disk.cpp) at each file of the second checkpoint, at the training
#   record and at COMPLETE: exit 1 with a message naming the file and "No space left on device";
#   the first checkpoint stays, nothing half-written is left beside it (no checkpoint.new, no
#   .partial file), and a resume without the fault writes the uninterrupted run's files.
# Usage: checkpoint_integrity_test.sh TRAIN FULL_DISK_SHIM [ALGO...]  (default: td3 ppo; ctest
# runs one algorithm per test, so that the two run side by side)
set -u
train=$1
shim=$2
shift 2
algos=("$@")
[ ${#algos[@]} -gt 0 ] || algos=(td3 ppo)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
failures=0
cases=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

source "$(dirname "$0")/results_files.sh"
same_files() {  # same_files FOLDER REFERENCE WHAT: the results files equal the reference's
  for f in progress.csv episodes.csv; do
    cmp -s <(strip_wall "$2/$f") <(strip_wall "$1/$f") || fail "$3: $f differs from the uninterrupted run's"
  done
  [ -f "$1/COMPLETE" ] || fail "$3: not COMPLETE"
}
# refused FOLDER PATTERN WHAT: the resume exits 2 naming PATTERN and changes nothing. The cases
# take turns between train --check --resume and train --resume, so that over a file's three
# damages and over each damage's files both are asked (the check must find what the resume
# finds) at one start of the train tool per case.
refused() {
  cases=$((cases + 1))
  cp -a "$1" "$work/before"
  local output status check=""
  [ $((cases % 2)) -eq 0 ] || check=--check
  output=$("$train" --out "$1" --resume --quiet $check 2>&1)
  status=$?
  if [ "$status" -ne 2 ] || ! grep -qE -- "$2" <<<"$output"; then
    fail "$3: resume $check -> exit $status, output: $output (expected exit 2 and: $2)"
  else
    echo "ok: $3 refused${check:+ by $check}: $(tail -n 1 <<<"$output" | cut -c1-160)"
  fi
  diff -r --exclude=.lock "$work/before" "$1" >/dev/null || fail "$3: the refused resume changed the folder"
  rm -rf "$work/before"
}

for algo in "${algos[@]}"; do
  case $algo in
    ppo) extra=(--set steps_per_epoch=100) ;;
    *) extra=(--set start_steps=50 --set update_after=50) ;;
  esac
  run=(--task hopper --variant rn --algo $algo --steps 300 --seed 1 --set eval_every=100 --set eval_episodes=1
       --set record_every=10 "${extra[@]}" --quiet)
  "$train" "${run[@]}" --out "$work/$algo" || fail "$algo: the uninterrupted run failed"
  files=$(cd "$work/$algo/checkpoint" && ls)
  [ -n "$files" ] && grep -q manifest.yaml <<<"$files" || fail "$algo: the checkpoint has no manifest: $files"

  # A stopped run's intact checkpoint: the check passes, naming its step, and changes nothing.
  cases=$((cases + 1))
  cp -a "$work/$algo" "$work/stopped" && rm "$work/stopped/COMPLETE"
  cp -a "$work/stopped" "$work/before"
  output=$("$train" --out "$work/stopped" --resume --check 2>&1)
  status=$?
  [ "$status" -eq 0 ] && grep -q "resumable: $work/stopped from step 300" <<<"$output" ||
    fail "$algo: check of an intact checkpoint -> exit $status, output: $output"
  diff -r --exclude=.lock "$work/before" "$work/stopped" >/dev/null || fail "$algo: the check changed the folder"
  rm -rf "$work/stopped" "$work/before"

  # Every file damaged in each way, one at a time.
  for f in $files; do
    for damage in flip cut delete; do
      cp -a "$work/$algo" "$work/damaged"
      path="$work/damaged/checkpoint/$f"
      case $damage in
        flip) python3 -c 'import sys; p = sys.argv[1]; b = bytearray(open(p, "rb").read()); b[len(b) // 2] ^= 0x5a; open(p, "wb").write(b)' "$path" ;;
        cut) truncate -s $(($(stat -c %s "$path") / 2)) "$path" ;;
        delete) rm "$path" ;;
      esac
      if [ "$f" = manifest.yaml ]; then
        pattern="checkpoint: .*/damaged/checkpoint/?(/manifest.yaml is damaged| has no manifest.yaml)"
      else
        pattern="checkpoint: .*/damaged/checkpoint/$f (is altered|holds [0-9]+ bytes, its manifest says|is missing)"
      fi
      refused "$work/damaged" "$pattern" "$algo: $f ($damage)"
      rm -rf "$work/damaged"
    done
  done
  cp -a "$work/$algo" "$work/damaged"
  echo "left here" > "$work/damaged/checkpoint/notes.txt"
  refused "$work/damaged" "checkpoint: .*/notes.txt is not in its manifest" "$algo: a file added"
  rm -rf "$work/damaged"

  # A full disk at each file of the second checkpoint (every replay segment is replay_*), at the
  # training record's second append, and at COMPLETE.
  targets=$(sed -E 's/^replay_.*\.seg$/replay_/' <<<"$files" | sort -u | sed 's|^|checkpoint.new/|')
  for at in $targets record.f32.gz COMPLETE; do
    cases=$((cases + 1))
    case $at in
      COMPLETE) skip=0 ;;
      record.f32.gz) skip=2 ;;  # its creation, then the first checkpoint's append
      *) skip=1 ;;
    esac
    output=$(FULL_DISK_AT="$at" FULL_DISK_SKIP=$skip LD_PRELOAD="$shim" "$train" "${run[@]}" --out "$work/full" 2>&1)
    status=$?
    if [ "$status" -ne 1 ] || ! grep -qE -- "${at//./\\.}.*: No space left on device" <<<"$output"; then
      fail "$algo: full disk at $at -> exit $status, output: $output"
    else
      echo "ok: $algo: full disk at $at: $(grep -m1 'No space' <<<"$output" | cut -c1-160)"
    fi
    left=$(cd "$work/full" && ls -d checkpoint.new *.partial 2>/dev/null)
    [ -z "$left" ] || fail "$algo: full disk at $at left $left behind"
    if [ "$at" != COMPLETE ]; then
      step=$(sed -n 's/^step: //p' "$work/full/checkpoint/trainer_state.yaml" 2>/dev/null)
      [ "$step" = 100 ] || fail "$algo: full disk at $at: the kept checkpoint is of step '$step', expected 100"
    fi
    "$train" --out "$work/full" --resume --quiet || fail "$algo: full disk at $at: the resume failed"
    same_files "$work/full" "$work/$algo" "$algo: full disk at $at, resumed"
    rm -rf "$work/full"
  done
done

echo "$cases cases, $failures failure(s)"
[ "$failures" -eq 0 ]
