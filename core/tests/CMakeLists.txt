inklearn_add_test(core_tests
  SOURCES params_test.cpp curve_axis_test.cpp mixture_test.cpp
  LIBS inklearn_core)
target_include_directories(core_tests PRIVATE ${VALIJSON_INCLUDE_DIR})
