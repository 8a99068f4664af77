# Plugin "gmm": full-covariance Gaussian mixture fitted by EM (k-means++ initialisation, BIC model
# selection). The reference baseline every other mixture plugin is compared against.
inklearn_add_plugin(gmm SOURCES src/gmm.cpp src/kernels.cpp LIBS inklearn_simd)
# kernels.cpp's loops vectorise: -fno-trapping-math lets the exponential's range select be a blend
# and -fno-math-errno keeps std::log a plain call (neither changes a value); -ffp-contract=off keeps
# FMA out of the x86-64-v3 clone so that it rounds exactly as the generic one.
set(gmm_kernel_flags -fno-trapping-math -fno-math-errno -ffp-contract=off)
target_compile_options(gmm PRIVATE ${gmm_kernel_flags})

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(gmm_tests SOURCES tests/gmm_tests.cpp LIBS inklearn_core)
  add_dependencies(gmm_tests gmm)
  # The kernels themselves, compiled into the test with the plugin's flags.
  inklearn_add_test(gmm_kernels_tests SOURCES tests/kernels_tests.cpp src/kernels.cpp LIBS inklearn_core inklearn_simd)
  target_include_directories(gmm_kernels_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_compile_options(gmm_kernels_tests PRIVATE ${gmm_kernel_flags})
endif()
