# The mixture-model interface contract, run against every mixture plugin in the build's plugin
# folder (`ctest -L conformance`). Plugins are discovered at run time, so a new plugin is covered
# by dropping it into the folder.
inklearn_add_test(conformance_tests SOURCES mixture_conformance_test.cpp LIBS inklearn_core LABEL conformance)
# Build the in-tree mixture plugins first (read after this folder: add the dependencies at the end).
function(conformance_tests_depend_on_plugins)
  foreach(plugin gmm acagmm fgmm fgmm-ceres)
    if(TARGET ${plugin})
      add_dependencies(conformance_tests ${plugin})
    endif()
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL conformance_tests_depend_on_plugins)
