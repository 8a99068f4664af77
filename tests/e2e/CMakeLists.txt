# End-to-end tests: CTest runs the real `inklearn` binary through driver.cmake, which then checks
# the outputs (files, JSON against the embedded schemas, metric bounds, exit codes, stderr).
# Label "e2e". Tests that need the LASA data print "E2E-SKIP: ..." and are reported as skipped
# when neither $INKLEARN_LASA_DIR nor ../shared/data/lasa/mat beside the checkout has it.
add_executable(inklearn_lasa_fixtures lasa_fixtures_main.cpp)
target_link_libraries(inklearn_lasa_fixtures PRIVATE inklearn_host_test_support)
# Figures: decodable, the expected size, not blank (helpers.cmake, expect_png).
add_executable(inklearn_png_check png_check_main.cpp)
target_link_libraries(inklearn_png_check PRIVATE opencv_core opencv_imgcodecs)

set(INKLEARN_E2E_CASES lasa_cshape lasa_sshape lasa_synthetic bad_data fit_csv fit_figures validate_configs plugins_json)
foreach(case ${INKLEARN_E2E_CASES})
  add_test(NAME e2e.${case}
    COMMAND ${CMAKE_COMMAND} -DCASE=${case} -DINKLEARN=$<TARGET_FILE:inklearn>
            -DFIXTURES=$<TARGET_FILE:inklearn_lasa_fixtures> -DPNG_CHECK=$<TARGET_FILE:inklearn_png_check>
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${case} -P ${CMAKE_CURRENT_SOURCE_DIR}/driver.cmake)
  set_tests_properties(e2e.${case} PROPERTIES LABELS e2e SKIP_REGULAR_EXPRESSION "E2E-SKIP:")
  inklearn_test_timeout(120 e2e.${case})
endforeach()

# `inklearn compare` and `inklearn bench` (study_driver.cmake).
foreach(case compare_pairs compare_inputs bench_resume bench_failure bench_bad_configs bench_table2 bench_crash
             bench_kill bench_shard)
  add_test(NAME e2e.${case}
    COMMAND ${CMAKE_COMMAND} -DCASE=${case} -DINKLEARN=$<TARGET_FILE:inklearn>
            -DFIXTURES=$<TARGET_FILE:inklearn_lasa_fixtures> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DCRASH_PLUGIN_DIR=${CMAKE_BINARY_DIR}/test-plugins/crash
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${case} -P ${CMAKE_CURRENT_SOURCE_DIR}/study_driver.cmake)
  set_tests_properties(e2e.${case} PROPERTIES LABELS e2e SKIP_REGULAR_EXPRESSION "E2E-SKIP:")
  inklearn_test_timeout(120 e2e.${case})
endforeach()

# The character pipeline (character_driver.cmake): 水 with each mixture plugin, a plain image
# through skeleton, swapped variants, converted inputs, bad inputs and config errors. The checker
# recomputes ink IoUs and DMP end points from the results' files.
add_executable(inklearn_character_check character_check_main.cpp)
target_link_libraries(inklearn_character_check PRIVATE inklearn_host_lib opencv_core opencv_imgcodecs opencv_imgproc)
foreach(case character_fgmm character_gmm character_acagmm character_fgmm_ceres character_skeleton character_swaps
             character_inputs character_bad_inputs character_validate character_stroke_measures character_lxgw)
  add_test(NAME e2e.${case}
    COMMAND ${CMAKE_COMMAND} -DCASE=${case} -DINKLEARN=$<TARGET_FILE:inklearn>
            -DCHECK=$<TARGET_FILE:inklearn_character_check> -DPNG_CHECK=$<TARGET_FILE:inklearn_png_check>
            -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${case} -P ${CMAKE_CURRENT_SOURCE_DIR}/character_driver.cmake)
  set_tests_properties(e2e.${case} PROPERTIES LABELS e2e)
  inklearn_test_timeout(120 e2e.${case})
endforeach()

# The executor (robot_driver.cmake): only where the mujoco-arm plugin is built (MuJoCo found).
if(TARGET mujoco-arm)
  foreach(case robot_water robot_bad_inputs robot_study)
    add_test(NAME e2e.${case}
      COMMAND ${CMAKE_COMMAND} -DCASE=${case} -DINKLEARN=$<TARGET_FILE:inklearn> -DPNG_CHECK=$<TARGET_FILE:inklearn_png_check>
              -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
              -DWORK=${CMAKE_CURRENT_BINARY_DIR}/work/${case} -P ${CMAKE_CURRENT_SOURCE_DIR}/robot_driver.cmake)
    set_tests_properties(e2e.${case} PROPERTIES LABELS e2e)
    inklearn_test_timeout(180 e2e.${case})
  endforeach()
endif()
# `inklearn report` in headless Chromium (report_e2e.py, Python standard library only): the 水
# study, the 60-character study (installed hanzi-writer-data; skipped without) and a LASA study with
# failed, missing and cut-off runs. Skipped with a message when chromium is not installed.
find_program(INKLEARN_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
find_program(INKLEARN_PYTHON3 python3)
foreach(case water sixty lasa_gaps)
  add_test(NAME e2e.report_${case}
    COMMAND ${INKLEARN_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/report_e2e.py ${case} --inklearn $<TARGET_FILE:inklearn>
            --png-check $<TARGET_FILE:inklearn_png_check> --fixtures $<TARGET_FILE:inklearn_lasa_fixtures>
            --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/work/report_${case})
  set_tests_properties(e2e.report_${case} PROPERTIES LABELS e2e SKIP_REGULAR_EXPRESSION "E2E-SKIP:")
  inklearn_test_timeout(240 e2e.report_${case})
endforeach()
inklearn_test_timeout(900 e2e.report_sixty)  # it runs the 180 runs first
# The catalogue of bad inputs (bad_inputs.py, docs/bad-inputs.md): every case a clear error, a
# non-zero exit, no crash, no hang, no partial results; the table it writes must equal the doc.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME e2e.bad_inputs
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/bad_inputs.py --inklearn $<TARGET_FILE:inklearn>
          --source ${PROJECT_SOURCE_DIR} --fixtures ${CMAKE_BINARY_DIR}/test-plugins
          --work ${CMAKE_CURRENT_BINARY_DIR}/work/bad_inputs --doc ${PROJECT_SOURCE_DIR}/docs/bad-inputs.md)
set_tests_properties(e2e.bad_inputs PROPERTIES LABELS e2e)
inklearn_test_timeout(900 e2e.bad_inputs)
