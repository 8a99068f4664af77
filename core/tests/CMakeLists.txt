inklearn_add_test(core_tests
  SOURCES params_test.cpp curve_axis_test.cpp mixture_test.cpp curved_em_test.cpp deviation_test.cpp time_encoding_test.cpp glyph_test.cpp
  LIBS inklearn_core)
target_include_directories(core_tests PRIVATE ${VALIJSON_INCLUDE_DIR})
target_compile_definitions(core_tests PRIVATE INKLEARN_CORE_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
