# Plugin "fgmm-ceres": fgmm plus a Ceres refinement of each curved axis. The only plugin that links Ceres.
inklearn_add_plugin(fgmm-ceres SOURCES src/fgmm_ceres.cpp src/refine.cpp LIBS Ceres::ceres)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(fgmm_ceres_tests SOURCES tests/fgmm_ceres_test.cpp LIBS inklearn_core)
  add_dependencies(fgmm_ceres_tests fgmm fgmm-ceres)
endif()
