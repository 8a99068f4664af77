# Plugin "skeleton" (stroke-extractor kind): strokes from a plain character image by thinning
# (package thinning), a skeleton graph, direction-continuity joins and writing-rule ordering.
inklearn_add_plugin(skeleton SOURCES src/skeleton.cpp src/graph.cpp src/join.cpp src/corners.cpp src/rules.cpp src/prior.cpp
  LIBS inklearn_glyph inklearn_stroke_measures opencv_core opencv_imgproc inklearn_thinning)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(skeleton_tests SOURCES tests/skeleton_test.cpp
    LIBS inklearn_core opencv_core opencv_imgcodecs opencv_imgproc)
  add_dependencies(skeleton_tests skeleton)
endif()
