# Added after the run: its train tool predates provenance.yaml. The build is the study's
# record of it (added_afterwards); what was not recorded is left out.
run_id: 297ca6637627bc58
build:
  commit: 716f010f622e4c672422dde1bd712141805dce08
  modified: false
  id: 716f010f622e
added_afterwards: 'results/matrix/README.md: every run trained by the worktree build
  of commit 716f010'
results_format: 2
