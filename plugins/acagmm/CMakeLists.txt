# Plugin "acagmm": active-curve-axis Gaussian mixture over core's curved-axis EM engine.
inklearn_add_plugin(acagmm SOURCES src/acagmm.cpp)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(acagmm_tests SOURCES tests/recovery_test.cpp LIBS inklearn_core)
  add_dependencies(acagmm_tests acagmm fgmm)
  # The tests compare with gmm, whose folder is read after this one: add the dependency at the end.
  function(acagmm_tests_depend_on_gmm)
    if(TARGET gmm)
      add_dependencies(acagmm_tests gmm)
    endif()
  endfunction()
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL acagmm_tests_depend_on_gmm)
endif()
