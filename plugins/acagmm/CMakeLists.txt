# Plugin "acagmm": active-curve-axis Gaussian mixture over the curved-axis EM engine (libs/curved-em).
inklearn_add_plugin(acagmm SOURCES src/acagmm.cpp LIBS inklearn_curved_em)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(acagmm_tests SOURCES tests/recovery_test.cpp LIBS inklearn_core)
  add_dependencies(acagmm_tests acagmm)
  # The tests also load fgmm and gmm, whose folders are read after this one: add them at the end.
  function(acagmm_tests_depend_on_plugins)
    foreach(plugin fgmm gmm)
      if(TARGET ${plugin})
        add_dependencies(acagmm_tests ${plugin})
      endif()
    endforeach()
  endfunction()
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL acagmm_tests_depend_on_plugins)
endif()
