# Plugin "gmr": Gaussian mixture regression (regressor kind). See README.md.
inklearn_add_plugin(gmr SOURCES src/gmr.cpp)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(gmr_tests SOURCES tests/gmr_test.cpp LIBS inklearn_core)
  add_dependencies(gmr_tests gmr)
endif()
