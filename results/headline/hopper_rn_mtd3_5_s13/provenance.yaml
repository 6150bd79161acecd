# Added after the run: its train tool predates provenance.yaml. The build is the study's
# record of it (added_afterwards); what was not recorded is left out.
run_id: e6d79e0ee42d908b
build:
  commit: abdd8bf4714af17f776fa4d34807b40faad2b047
  modified: false
  id: abdd8bf4714a
added_afterwards: 'results/headline/README.md: trained by the worktree build of commit
  abdd8bf (seeds 10-14: config/experiments/headline_seeds_block1.yaml)'
results_format: 2
