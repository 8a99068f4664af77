# Benchmark of the gmr plugin (issue 2): K = 8 on (t, x, y), condition on t, 1000 queries.
# Run with bench/gmr/run.sh BUILD_DIR; see README.md.
add_executable(bench_gmr gmr_bench.cpp)
target_link_libraries(bench_gmr PRIVATE inklearn_core)
target_include_directories(bench_gmr PRIVATE ${PROJECT_SOURCE_DIR}/bench/common)
if(TARGET gmr)
  add_dependencies(bench_gmr gmr)
endif()
