# Benchmark of the dmp plugin (issue 2): 2-D demo of 1000 samples, 50 basis functions; learning,
# a 1000-step rollout and its RMSE to the demo. Reads a LASA .mat demo with matio when given one.
# Run with bench/dmp/run.sh BUILD_DIR; see README.md.
add_executable(bench_dmp dmp_bench.cpp)
target_link_libraries(bench_dmp PRIVATE inklearn_core ${MATIO_LIBRARY})
target_include_directories(bench_dmp PRIVATE ${PROJECT_SOURCE_DIR}/bench/common ${MATIO_INCLUDE_DIR})
if(TARGET dmp)
  add_dependencies(bench_dmp dmp)
endif()
