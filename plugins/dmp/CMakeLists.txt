# Plugin "dmp": discrete dynamical movement primitive (movement-primitive kind). See README.md.
inklearn_add_plugin(dmp SOURCES src/dmp.cpp LIBS inklearn_simd)
# The activations' pass is cloned by CPU (inklearn/simd/clones.hpp); no FMA contraction keeps its
# clones rounding as the generic one.
target_compile_options(dmp PRIVATE -ffp-contract=off)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(dmp_tests SOURCES tests/dmp_test.cpp LIBS inklearn_core inklearn_simd)
  add_dependencies(dmp_tests dmp)
endif()
