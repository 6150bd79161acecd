# Shell helpers for comparing a run's results files (sourced by the train tool's tests and
# bench/probe_kills.sh).

# strip_wall FILE: the CSV without its wall_ columns, the only ones that measure wall-clock time.
strip_wall() {
  awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) keep[i] = $i !~ /^wall_/ }
           { line = ""; for (i = 1; i <= NF; i++) if (keep[i]) line = line $i ","; print line }' "$1"
}
