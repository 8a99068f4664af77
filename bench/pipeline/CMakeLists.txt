# Benchmarks of the character pipeline (docs/character-pipeline.md), JSON lines on stdout:
#   character_bench  per-stage times of the pipeline on one character (水 by default)
#   character_sweep  the pipeline on every character of a data folder: image metrics, ink IoU,
#                    half-size IoU and DMP errors per character, medians at the end; exits 1 when
#                    a DMP reproduction misses the error bound (the 60-character check)
# Both run exactly what `inklearn run` runs (the pipeline's own functions, through the plugin
# registry), so they link the host library and read its internal pipeline header.
add_library(inklearn_bench_pipeline STATIC run_support.cpp)
target_link_libraries(inklearn_bench_pipeline PUBLIC inklearn_host_lib)
target_include_directories(inklearn_bench_pipeline PUBLIC ${PROJECT_SOURCE_DIR}/host/src ${PROJECT_SOURCE_DIR}/bench/common)
target_compile_definitions(inklearn_bench_pipeline PUBLIC INKLEARN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  INKLEARN_PLUGIN_DIR="${INKLEARN_PLUGIN_DIR}")

add_executable(character_bench character_bench.cpp)
target_link_libraries(character_bench PRIVATE inklearn_bench_pipeline CLI11::CLI11)
add_executable(character_sweep character_sweep.cpp)
target_link_libraries(character_sweep PRIVATE inklearn_bench_pipeline CLI11::CLI11)
foreach(plugin hanzi-strokes skeleton gmm acagmm fgmm fgmm-ceres gmr fgmr dmp brush iqa)
  if(TARGET ${plugin})
    add_dependencies(character_bench ${plugin})
    add_dependencies(character_sweep ${plugin})
  endif()
endforeach()

# The 60-character check: every stroke's DMP reproduction within 0.5 % of its length (about 20 s;
# skipped without the installed hanzi-writer-data package, scripts/setup-hanzi.sh).
if(INKLEARN_BUILD_TESTS)
  set_target_properties(character_sweep PROPERTIES EXCLUDE_FROM_ALL OFF)  # the test below runs it
  add_test(NAME e2e.character_dmp_60
    COMMAND character_sweep ${PROJECT_SOURCE_DIR}/configs/default.json --set "/metrics=[]" --set /outputs/figures=false
            --max-dmp-error 0.005)
  set_tests_properties(e2e.character_dmp_60 PROPERTIES LABELS e2e SKIP_RETURN_CODE 77)
  inklearn_test_timeout(600 e2e.character_dmp_60)
endif()
