# The interface contract of every plugin kind (mixture model, regressor, movement primitive,
# stroke extractor, renderer, metric, executor), run against every plugin of that kind in the build's plugin
# folder (`ctest -L conformance`), or in $INKLEARN_CONFORMANCE_PLUGIN_DIR for an out-of-tree
# plugin (docs/writing-a-plugin.md). Plugins are discovered at run time.
inklearn_add_test(conformance_tests
  SOURCES mixture_conformance_test.cpp regressor_conformance_test.cpp primitive_conformance_test.cpp
          extractor_conformance_test.cpp renderer_conformance_test.cpp metric_conformance_test.cpp
          executor_conformance_test.cpp
  LIBS inklearn_core inklearn_glyph inklearn_time_encoding LABEL conformance)
# Build the in-tree plugins first (read after this folder: add the dependencies at the end).
function(conformance_tests_depend_on_plugins)
  get_property(plugins GLOBAL PROPERTY INKLEARN_PLUGIN_TARGETS)
  foreach(plugin ${plugins})
    add_dependencies(conformance_tests ${plugin})
  endforeach()
endfunction()
cmake_language(DEFER DIRECTORY ${PROJECT_SOURCE_DIR} CALL conformance_tests_depend_on_plugins)
