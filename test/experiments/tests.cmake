# The experiment tools (scripts/sweep, report, diagnose) and the experiment files: Python
# unittest suites, given the train tool under test. Included by CMakeLists.txt when testing.
set(POMDP_RL_EXPERIMENT_TESTS
  test_experiment_files  # every file under config/experiments expands and the train tool accepts it
  test_sweep_local       # runs, skips, resumes, bad input; real tiny runs
  test_sweep_slurm       # a job array on a single-node Slurm the test starts and stops
  test_report            # the report on results with known answers
  test_claims            # declared claims: each verdict kind, Holm by hand, bad claims, the sequential null
  test_diagnose          # the staged diagnostic with a tiny budget
  test_registry          # the Python tools and the docs hold no names of their own
  test_coverage          # TriMap on known clusters, the coverage figures from real training records
  test_watch             # the live table and PNG of real runs, read only
)
foreach(name ${POMDP_RL_EXPERIMENT_TESTS})
  string(REGEX REPLACE "^test_" "experiments_" test_name ${name})  # e.g. experiments_sweep_local
  add_test(NAME ${test_name}
    COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/test/experiments/${name}.py --train $<TARGET_FILE:train>)
  set_tests_properties(${test_name} PROPERTIES TIMEOUT 600)
endforeach()
