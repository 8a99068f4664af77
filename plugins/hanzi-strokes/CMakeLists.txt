# Plugin "hanzi-strokes" (stroke-extractor kind): splits a character image into strokes with the
# outlines and medians of its hanzi-writer-data document. Pure C++ on the glyph package (libs/glyph).
inklearn_add_plugin(hanzi-strokes SOURCES src/hanzi_strokes.cpp src/assign.cpp src/otsu.cpp LIBS inklearn_glyph)

if(INKLEARN_BUILD_TESTS)
  # The tests read the committed PNGs with OpenCV's codecs (the plugin itself does not use OpenCV).
  inklearn_add_test(hanzi_strokes_tests SOURCES tests/hanzi_strokes_test.cpp tests/render_test.cpp
    LIBS inklearn_glyph opencv_core opencv_imgcodecs)
  add_dependencies(hanzi_strokes_tests hanzi-strokes)
endif()
