# Shared engines: one package per folder, each a static library over core (docs/architecture.md,
# "Dependency rule"). Plugins and the host link the ones they use; no package here includes a
# plugin or the host.
file(GLOB lib_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${lib_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
