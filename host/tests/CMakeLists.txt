# Host unit tests. support/ writes small LASA-format .mat files with matio (also used by the
# end-to-end fixtures in tests/e2e).
add_library(inklearn_host_test_support STATIC support/lasa_fixtures.cpp)
target_include_directories(inklearn_host_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/support
  PRIVATE ${MATIO_INCLUDE_DIR})
target_link_libraries(inklearn_host_test_support PUBLIC inklearn_host_lib PRIVATE ${MATIO_LIBRARY} ZLIB::ZLIB)

inklearn_add_test(host_tests
  SOURCES csv_test.cpp config_test.cpp lasa_data_test.cpp trajectory_metrics_test.cpp
          results_dir_test.cpp plot_test.cpp fit_test.cpp cli_test.cpp
          study_stats_test.cpp study_runs_test.cpp compare_test.cpp fit_cache_test.cpp
          image_header_test.cpp cli_robustness_test.cpp
  LIBS inklearn_host_lib inklearn_host_test_support opencv_core opencv_imgcodecs)
target_include_directories(host_tests PRIVATE ${PROJECT_SOURCE_DIR}/host/src)  # io/mat5_layout.hpp, io/image.hpp
# The study report (host/src/report); its private headers are the host's src/.
inklearn_add_test(report_tests SOURCES report_test.cpp LIBS inklearn_host_lib)
target_include_directories(report_tests PRIVATE ${PROJECT_SOURCE_DIR}/host/src)
# compare_test evaluates the iqa metric plugins from the build's plugin folder.
if(TARGET iqa)
  add_dependencies(host_tests iqa)
endif()
# The command line's robustness end to end (cli_robustness_e2e.py, Python standard library only):
# interrupts (SIGINT, SIGTERM) leave no temporary folders, --out never over an input, study folders.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME host.cli_robustness_e2e
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/cli_robustness_e2e.py --inklearn $<TARGET_FILE:inklearn>
          --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/work/cli_robustness_e2e)
set_tests_properties(host.cli_robustness_e2e PROPERTIES LABELS e2e)
inklearn_test_timeout(300 host.cli_robustness_e2e)
