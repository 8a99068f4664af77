# inklearn_add_test(<target> SOURCES ... [LIBS ...] [LABEL label])
# One Catch2 v2 executable per package; each TEST_CASE becomes a CTest test.
function(inklearn_add_test name)
  cmake_parse_arguments(ARG "" "LABEL" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE Catch2::Catch2WithMain ${ARG_LIBS})
  # inklearn/test/plugins.hpp: the build's plugin libraries (INKLEARN_TEST_PLUGIN_DIR below).
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/support/include)
  target_compile_definitions(${name} PRIVATE
    INKLEARN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    INKLEARN_LASA_DEFAULT_DIR="${PROJECT_SOURCE_DIR}/../shared/data/lasa/mat"
    INKLEARN_TEST_PLUGIN_DIR="${INKLEARN_PLUGIN_DIR}")
  if(NOT ARG_LABEL)
    set(ARG_LABEL unit)
  endif()
  catch_discover_tests(${name} TEST_PREFIX "${name}." PROPERTIES LABELS ${ARG_LABEL})
endfunction()

# inklearn_add_library(<target> [LIBS ...] [PRIVATE_LIBS ...])
# A shared-engine package of libs/: a static, position-independent library of the package's
# src/*.cpp with include/ as its public headers; it links core and the LIBS given. Its tests/
# folder (when INKLEARN_BUILD_TESTS) is added too.
function(inklearn_add_library name)
  cmake_parse_arguments(ARG "" "" "LIBS;PRIVATE_LIBS" ${ARGN})
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
  add_library(${name} STATIC ${sources})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(${name} PUBLIC inklearn_core ${ARG_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  if(INKLEARN_BUILD_TESTS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/tests/CMakeLists.txt)
    add_subdirectory(tests)
  endif()
endfunction()

# Sanitizer builds run several times slower than Release: scripts/sanitize.sh configures
# INKLEARN_TEST_TIME_SCALE (and exports it, for the drivers' own command timeouts), and every
# time limit set with inklearn_test_timeout() is multiplied by it.
set(INKLEARN_TEST_TIME_SCALE 1 CACHE STRING "Factor on every end-to-end test's time limit (sanitizer builds: 4)")

# inklearn_test_timeout(<seconds> <test>...): TIMEOUT of the tests, scaled as above.
function(inklearn_test_timeout seconds)
  math(EXPR scaled "${seconds} * ${INKLEARN_TEST_TIME_SCALE}")
  set_tests_properties(${ARGN} PROPERTIES TIMEOUT ${scaled})
endfunction()
