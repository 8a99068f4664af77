# Benchmarks: each subfolder builds programs that print one JSON line per measurement. They are
# left out of the default build, which scripts/test.sh runs (no test needs them, but for
# character_sweep, see pipeline/): `--target benchmarks` builds them all (.ci/run does, after the
# tests), `--target <program>` one.
file(GLOB bench_dirs LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
add_custom_target(benchmarks)
foreach(dir ${bench_dirs})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir} EXCLUDE_FROM_ALL)
    get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
    if(targets)
      add_dependencies(benchmarks ${targets})
    endif()
  endif()
endforeach()
