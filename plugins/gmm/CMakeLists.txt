# Plugin "gmm": full-covariance Gaussian mixture fitted by EM (k-means++ initialisation, BIC model
# selection). The reference baseline every other mixture plugin is compared against.
inklearn_add_plugin(gmm SOURCES src/gmm.cpp src/kernels.cpp LIBS inklearn_simd)
# kernels.cpp's loops vectorise: -fno-trapping-math lets the exponential's range select be a blend
# and -fno-math-errno keeps std::log a plain call (neither changes a value); -ffp-contract=off keeps
# FMA out of the x86-64-v3 clone so that it rounds exactly as the generic one.
target_compile_options(gmm PRIVATE -fno-trapping-math -fno-math-errno -ffp-contract=off)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(gmm_tests SOURCES tests/gmm_tests.cpp LIBS inklearn_core)
  add_dependencies(gmm_tests gmm)
endif()
