# `inklearn bench --slurm` on a private single-node Slurm cluster (cluster.sh): the same per-run
# metrics as --jobs 2, a killed task resumed with nothing lost or doubled. Skipped with a message
# when no cluster can start here (no Slurm packages, not root).
add_test(NAME slurm.bench
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run_test.sh ${CMAKE_CURRENT_BINARY_DIR}/work
          ${CMAKE_COMMAND} -DINKLEARN=$<TARGET_FILE:inklearn> -DFIXTURES=$<TARGET_FILE:inklearn_lasa_fixtures>
          -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/test
          -P ${CMAKE_CURRENT_SOURCE_DIR}/slurm_driver.cmake)
set_tests_properties(slurm.bench PROPERTIES LABELS e2e SKIP_REGULAR_EXPRESSION "E2E-SKIP:" RUN_SERIAL ON)
inklearn_test_timeout(240 slurm.bench)
