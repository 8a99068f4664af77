# Benchmarks of the mixture-model plugins: fit time and time per iteration on 水 and synthetic
# curves (growth with N and K), the fuzzy-phase study over the 60 characters, and the BIC scan.
# Prints one JSON line per measurement; see README.md and run.sh.
add_executable(mixture_bench mixture_bench.cpp ink.cpp)
target_link_libraries(mixture_bench PRIVATE inklearn_core opencv_imgcodecs opencv_core)
target_include_directories(mixture_bench PRIVATE ${PROJECT_SOURCE_DIR}/bench/common)
target_compile_definitions(mixture_bench PRIVATE
  INKLEARN_PLUGIN_DIR="${INKLEARN_PLUGIN_DIR}"
  INKLEARN_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Build the mixture plugins that exist in this configuration (known once every folder is read).
function(mixture_bench_depend_on_plugins)
  foreach(plugin gmm acagmm fgmm fgmm-ceres)
    if(TARGET ${plugin})
      add_dependencies(mixture_bench ${plugin})
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL mixture_bench_depend_on_plugins)
