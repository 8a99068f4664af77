# Plugin "gmm": full-covariance Gaussian mixture fitted by EM (k-means++ initialisation, BIC model
# selection). The reference baseline every other mixture plugin is compared against.
inklearn_add_plugin(gmm SOURCES src/gmm.cpp)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(gmm_tests SOURCES tests/gmm_tests.cpp LIBS inklearn_core)
  add_dependencies(gmm_tests gmm)
endif()
