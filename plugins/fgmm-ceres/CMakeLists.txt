# Plugin "fgmm-ceres": fgmm plus a Ceres refinement of each curved axis. The only plugin that links Ceres.
inklearn_add_plugin(fgmm-ceres SOURCES src/fgmm_ceres.cpp src/refine.cpp LIBS inklearn_curved_em Ceres::ceres)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(fgmm_ceres_tests SOURCES tests/fgmm_ceres_test.cpp LIBS inklearn_core)
  add_dependencies(fgmm_ceres_tests fgmm-ceres)
  function(fgmm_ceres_tests_depend_on_fgmm)  # the test compares with fgmm, when it is built
    if(TARGET fgmm)
      add_dependencies(fgmm_ceres_tests fgmm)
    endif()
  endfunction()
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL fgmm_ceres_tests_depend_on_fgmm)
endif()
