# Added after the run: its train tool predates provenance.yaml. The build is the study's
# record of it (added_afterwards); what was not recorded is left out.
run_id: a67a362d8510fbf1
build:
  commit: unknown
  modified: null
  id: unknown
added_afterwards: results/reduced/README.md names no build; its runs were committed
  in dbe53af and abfdc65, trained by a build of main of those days
results_format: 1
