# Plugin "brush": the brush-ellipse renderer of method.md §7 / paper Eq. 36 (renderer kind). See README.md.
inklearn_add_plugin(brush SOURCES src/brush.cpp LIBS inklearn_simd)
# The row spans' pass is cloned by CPU (inklearn/simd/clones.hpp); no FMA contraction keeps its
# clones rounding as the generic one (the same ink on every CPU), and sqrt without errno lets it
# vectorise, and so do its selects and roundings without trapping math (none changes a value).
target_compile_options(brush PRIVATE -ffp-contract=off -fno-math-errno -fno-trapping-math)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(brush_tests SOURCES tests/brush_test.cpp LIBS inklearn_deviation)
  add_dependencies(brush_tests brush)
endif()
