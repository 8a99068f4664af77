# IQA benchmark: each metric of the `iqa` plugin library (loaded through the plugin registry) on
# the 256x256 pairs of tests/data/iqa, and all eight together per pair. One JSON line each.
add_executable(iqa_bench iqa_bench.cpp)
target_include_directories(iqa_bench PRIVATE ${PROJECT_SOURCE_DIR}/bench)
target_link_libraries(iqa_bench PRIVATE inklearn_core opencv_core opencv_imgcodecs)
target_compile_definitions(iqa_bench PRIVATE
  INKLEARN_BENCH_PLUGIN_DIR="${INKLEARN_PLUGIN_DIR}" INKLEARN_BENCH_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data/iqa")
if(TARGET iqa)
  add_dependencies(iqa_bench iqa)
endif()
