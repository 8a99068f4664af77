inklearn_add_test(curved_em_tests SOURCES curved_em_test.cpp LIBS inklearn_curved_em inklearn_simd)
target_compile_definitions(curved_em_tests PRIVATE INKLEARN_CURVED_EM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
target_include_directories(curved_em_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
