# Shell helpers of the train tool's tests (sourced by them and by bench/probe_kills.sh): a refusal
# checked, and a run's results files compared.

# expect_refused PATTERN ARGS...: "$train" ARGS exits 2 with PATTERN (an extended regex) in its
# output. Uses the caller's $train and fail, and counts the case in $cases.
expect_refused() {
  cases=$((${cases:-0} + 1))
  local pattern=$1
  shift
  local output status
  output=$("$train" "$@" 2>&1)
  status=$?
  if [ "$status" -ne 2 ] || ! grep -qE -- "$pattern" <<<"$output"; then
    fail "train $* -> exit $status, output: $output (expected exit 2 and: $pattern)"
  else
    echo "ok: refused: $(tail -n 1 <<<"$output" | cut -c1-150)"
  fi
}

# strip_wall FILE: the CSV without its wall_ columns, the only ones that measure wall-clock time.
strip_wall() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) keep[i] = $i !~ /^wall_/ }
           { line = ""; for (i = 1; i <= NF; i++) if (keep[i]) line = line $i ","; print line }' "$1"
}
