inklearn_add_test(glyph_tests SOURCES glyph_test.cpp LIBS inklearn_glyph)
