# Plugin "dmp": discrete dynamical movement primitive (movement-primitive kind). See README.md.
inklearn_add_plugin(dmp SOURCES src/dmp.cpp)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(dmp_tests SOURCES tests/dmp_test.cpp LIBS inklearn_core)
  add_dependencies(dmp_tests dmp)
endif()
