# Plugin "brush": the brush-ellipse renderer of method.md §7 / paper Eq. 36 (renderer kind). See README.md.
inklearn_add_plugin(brush SOURCES src/brush.cpp)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(brush_tests SOURCES tests/brush_test.cpp LIBS inklearn_deviation)
  add_dependencies(brush_tests brush)
endif()
