#!/usr/bin/env bash
# probe_kills: SIGKILLs at random moments, then resumes, for every algorithm: each resumed run's
# progress.csv and episodes.csv (but their wall_ columns) must equal its uninterrupted run's.
# Usage: [ALGORITHMS="td3 ppo"] bench/probe_kills.sh TRAIN [KILLS_PER_ALGORITHM (default 5)] [SEED (default 1)]
# Prints one line per kill (where it fell: the steps the checkpoint held) and the totals.
set -u
train=${1:?usage: probe_kills.sh TRAIN [KILLS] [SEED]}
kills=${2:-5}
RANDOM=${3:-1}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

source "$(dirname "$0")/../test/results_files.sh"

identical=0 differing=0 total_kills=0
for algo in ${ALGORITHMS:-td3 mtd3 sac msac ppo lstm_td3}; do
  case $algo in
    ppo) extra=(--set steps_per_epoch=500) ;;
    lstm_td3) extra=(--set start_steps=300 --set update_after=300 --set history=3 --set width=32) ;;
    *) extra=(--set start_steps=300 --set update_after=300) ;;
  esac
  run=(--task hopper --variant rn --algo "$algo" --steps 3000 --seed 2 --set eval_every=500 --set eval_episodes=1
       "${extra[@]}" --quiet)
  start=$(date +%s.%N)
  "$train" "${run[@]}" --out "$work/$algo" || { echo "$algo: the uninterrupted run failed"; exit 1; }
  length=$(echo "$(date +%s.%N) - $start" | bc)
  for k in $(seq "$kills"); do
    folder="$work/${algo}_kill$k"
    resumes=0
    "$train" "${run[@]}" --out "$folder" &
    while :; do
      pid=$!
      sleep "$(echo "scale=3; $length * $RANDOM / 32768" | bc)"
      kill -9 "$pid" 2>/dev/null
      wait "$pid" 2>/dev/null
      [ -f "$folder/COMPLETE" ] && break
      held=$(sed -n 's/^step: //p' "$folder/checkpoint/trainer_state.yaml" 2>/dev/null)
      resumes=$((resumes + 1))
      total_kills=$((total_kills + 1))
      printf '%s kill %d.%d: checkpoint of step %s\n' "$algo" "$k" "$resumes" "${held:-none}"
      # Killed before config.yaml was written: nothing to resume, the run starts again.
      if [ -f "$folder/config.yaml" ]; then "$train" --out "$folder" --resume --quiet &
      else rm -rf "$folder"; "$train" "${run[@]}" --out "$folder" & fi
    done
    same=1
    for f in progress.csv episodes.csv; do
      cmp -s <(strip_wall "$work/$algo/$f") <(strip_wall "$folder/$f") || same=0
    done
    if [ "$same" = 1 ]; then identical=$((identical + 1)); else differing=$((differing + 1)); echo "$algo kill $k: DIFFERS"; fi
  done
done
echo "kills: $total_kills over $((identical + differing)) runs; resumed runs identical to the uninterrupted run: $identical; differing: $differing"
[ "$differing" -eq 0 ]
