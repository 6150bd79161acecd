# Added after the run: its train tool predates provenance.yaml. The build is the study's
# record of it (added_afterwards); what was not recorded is left out.
run_id: ea27f3198d527cd9
build:
  commit: abdd8bf4714af17f776fa4d34807b40faad2b047
  modified: false
  id: abdd8bf4714a
added_afterwards: 'results/headline/README.md: every run trained by the worktree build
  of commit abdd8bf (seeds 3-9: config/experiments/headline_seeds.yaml, by the same
  worktree build)'
results_format: 2
