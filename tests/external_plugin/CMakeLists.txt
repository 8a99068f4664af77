# A plugin built outside this tree against the exported core, loaded by the unchanged host.
if(NOT TARGET inklearn)
  return()
endif()
add_test(NAME e2e.external_plugin
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/run.sh ${CMAKE_BINARY_DIR} $<TARGET_FILE:inklearn>)
set_tests_properties(e2e.external_plugin PROPERTIES LABELS e2e)
inklearn_test_timeout(300 e2e.external_plugin)
