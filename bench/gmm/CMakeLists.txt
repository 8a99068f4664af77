# GMM EM benchmark: the inklearn `gmm` plugin (loaded through the plugin registry) against
# Armadillo's gmm_full in the same process; sklearn_gmm.py runs scikit-learn on the same files.
# run.sh runs all three and prints the ratios.
find_package(Armadillo)
if(NOT ARMADILLO_FOUND)
  message(STATUS "bench/gmm: Armadillo not found (Debian libarmadillo-dev); gmm_em_bench is not built")
  return()
endif()
add_executable(gmm_em_bench gmm_em_bench.cpp)
target_include_directories(gmm_em_bench PRIVATE ${PROJECT_SOURCE_DIR}/bench ${ARMADILLO_INCLUDE_DIRS})
target_link_libraries(gmm_em_bench PRIVATE inklearn_core ${ARMADILLO_LIBRARIES})
# One thread: Armadillo's EM is parallel only when compiled with OpenMP; make sure it is not.
target_compile_definitions(gmm_em_bench PRIVATE ARMA_DONT_USE_OPENMP
  INKLEARN_BENCH_PLUGIN_DIR="${INKLEARN_PLUGIN_DIR}")
if(TARGET gmm)
  add_dependencies(gmm_em_bench gmm)
endif()
