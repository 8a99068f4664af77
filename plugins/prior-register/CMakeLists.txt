# Plugin "prior-register" (stroke-extractor kind): the character's prior registered to an image
# written by anyone (libs/registration), every ink pixel labelled with its stroke. See README.md.
inklearn_add_plugin(prior-register SOURCES src/prior_register.cpp LIBS inklearn_registration inklearn_glyph)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(prior_register_tests SOURCES tests/prior_register_test.cpp LIBS inklearn_registration inklearn_glyph)
  add_dependencies(prior_register_tests prior-register)
endif()
