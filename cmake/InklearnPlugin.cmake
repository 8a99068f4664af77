# inklearn_add_plugin(<target> SOURCES ... [LIBS ...])
# Builds a MODULE named inklearn_plugin_<target>.so into the plugin folder. It links only core
# (and the LIBS given), exports exactly one symbol (the descriptor, see plugin.map) and must
# resolve every symbol at link time. Used in-tree and, through the exported package config,
# by plugins built outside this tree.
set(INKLEARN_PLUGIN_MAP ${CMAKE_CURRENT_LIST_DIR}/plugin.map CACHE INTERNAL "")
function(inklearn_add_plugin name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_library(${name} MODULE ${ARG_SOURCES})
  if(TARGET inklearn_core)
    target_link_libraries(${name} PRIVATE inklearn_core ${ARG_LIBS})
  else()
    target_link_libraries(${name} PRIVATE inklearn::core ${ARG_LIBS})
  endif()
  target_link_options(${name} PRIVATE -Wl,--no-undefined -Wl,--version-script=${INKLEARN_PLUGIN_MAP})
  set_property(TARGET ${name} APPEND PROPERTY LINK_DEPENDS ${INKLEARN_PLUGIN_MAP})
  set_target_properties(${name} PROPERTIES PREFIX "inklearn_plugin_" OUTPUT_NAME ${name})
  if(INKLEARN_PLUGIN_DIR)
    set_target_properties(${name} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${INKLEARN_PLUGIN_DIR})
  endif()
  if(INKLEARN_PLUGIN_INSTALL_DIR)
    install(TARGETS ${name} LIBRARY DESTINATION ${INKLEARN_PLUGIN_INSTALL_DIR})
  endif()
endfunction()
