# Plugin "fgmm": AcaGMM plus the fuzzy C-means phase (method.md §2.6), over the engine of libs/curved-em.
inklearn_add_plugin(fgmm SOURCES src/fgmm.cpp LIBS inklearn_curved_em)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(fgmm_tests SOURCES tests/fewer_components_test.cpp LIBS inklearn_core opencv_imgcodecs opencv_core)
  add_dependencies(fgmm_tests fgmm)
  # The tests compare with gmm, whose folder is read after this one: add the dependency at the end.
  function(fgmm_tests_depend_on_gmm)
    if(TARGET gmm)
      add_dependencies(fgmm_tests gmm)
    endif()
  endfunction()
  cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL fgmm_tests_depend_on_gmm)
endif()
