# Plugin "fgmr": FGMM regression along the components' (curved) axes (regressor kind). See README.md.
inklearn_add_plugin(fgmr SOURCES src/fgmr.cpp)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(fgmr_tests SOURCES tests/fgmr_test.cpp LIBS inklearn_time_encoding inklearn_deviation)
  add_dependencies(fgmr_tests fgmr)
endif()
