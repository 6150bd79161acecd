#!/usr/bin/env bash
# The rollout tool: --help, exit code 2 with a message naming the field on bad input, and a run.
set -u
rollout=$1
failures=0

expect() {  # expect CODE PATTERN ARGS...: exit code CODE and output matching PATTERN
  local code=$1 pattern=$2
  shift 2
  local output status
  output=$("$rollout" "$@" 2>&1)
  status=$?
  if [ "$status" -ne "$code" ] || ! grep -qE -- "$pattern" <<<"$output"; then
    echo "FAIL: rollout $* -> exit $status (expected $code), output:"
    echo "$output" | head -20
    echo "(expected a line matching: $pattern)"
    failures=$((failures + 1))
  else
    echo "ok: rollout $*"
  fi
}

expect 0 "--variant" --help
help=$("$rollout" --help)
for option in --task --variant --episodes --seed --policy --model --reward --quiet; do
  if ! grep -q -- "$option" <<<"$help"; then
    echo "FAIL: --help does not explain $option"
    failures=$((failures + 1))
  fi
done
expect 2 "--task: unknown task 'swimmer' \\(allowed: [a-z0-9_, ]*, or a task file .yaml\\)" --task swimmer
expect 2 "variant: unknown stage 'xyz'" --variant xyz
expect 2 "flk:p must be in \[0, 1\]" --variant flk:p=1.5
expect 2 "rn:sigma must be >= 0" --variant rn:sigma=-1
expect 2 "dly:k must be an integer in \[0, 1000\], got -2" --variant dly:k=-2
expect 2 "--episodes: must be an integer >= 1, got '0'" --episodes 0
expect 2 "--seed: must be an integer in \[0, 2\^64 - 1 = 18446744073709551615\], got '-1'" --seed=-1
expect 2 "variant: 'rv\+' has an empty stage" --variant "rv+"
expect 2 "--policy" --policy clever
expect 2 "reward: " --reward avg:0
expect 2 "model_path: cannot load" --model /nonexistent.xml
expect 2 "model_path: .* is not a hopper" --task hopper --model "$(dirname "$0")/../models/walker2d.xml"
expect 0 "rn:sigma=0.1: return .* steps/s" --task hopper --variant rn --episodes 3 --seed 0
expect 0 "episode   1  length" --task inverted_pendulum --episodes 2 --policy zero
expect 0 "^dly:k=1 +11 " --task hopper --variant all --episodes 2
expect 0 "rv\+flk:p=0.2: return" --task hopper --episodes 2 --variant "$(dirname "$0")/../config/variants/rv_flicker.yaml"
expect 0 "qnt:step=0.01\+bias:sigma=0.05,tau=200: return" --task hopper --episodes 2 \
  --variant "$(dirname "$0")/../config/variants/encoder_faults.yaml"

# The same seed gives the same returns; another seed other returns.
a=$("$rollout" --task walker2d --variant rsm --episodes 3 --seed 4 | grep -o 'return [-0-9.]* +- [0-9.]*')
b=$("$rollout" --task walker2d --variant rsm --episodes 3 --seed 4 | grep -o 'return [-0-9.]* +- [0-9.]*')
c=$("$rollout" --task walker2d --variant rsm --episodes 3 --seed 5 | grep -o 'return [-0-9.]* +- [0-9.]*')
if [ "$a" != "$b" ] || [ "$a" = "$c" ]; then
  echo "FAIL: determinism: seed 4 gave '$a' and '$b', seed 5 gave '$c'"
  failures=$((failures + 1))
fi

echo "$failures failure(s)"
[ "$failures" -eq 0 ]
