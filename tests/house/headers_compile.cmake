cmake_minimum_required(VERSION 3.25)
# Every public header of core compiles on its own with a second compiler (clang), so an
# out-of-tree plugin is not bound to the compiler the project is built with (docs/architecture.md,
# "ABI version"). Each header is parsed alone (-fsyntax-only), which also checks that it includes
# what it uses.
#   cmake -DSOURCE_DIR=<checkout> -DBINARY_DIR=<build>/core -DCXX=<clang++> -DINCLUDES="<dir>;..." -P headers_compile.cmake
get_filename_component(SOURCE_DIR "${SOURCE_DIR}" ABSOLUTE)
file(GLOB_RECURSE headers ${SOURCE_DIR}/core/include/*.hpp)
if(NOT headers)
  message(FATAL_ERROR "headers compile: no headers under ${SOURCE_DIR}/core/include: wrong SOURCE_DIR?")
endif()
list(SORT headers)
set(flags -std=c++20 -fsyntax-only -Wall -Wextra -Wno-pragma-once-outside-header -I${SOURCE_DIR}/core/include -I${BINARY_DIR}/include)
foreach(dir IN LISTS INCLUDES)
  if(NOT dir STREQUAL "/usr/include")  # already searched; -isystem on it breaks #include_next
    list(APPEND flags -isystem ${dir})
  endif()
endforeach()
set(failed "")
foreach(h ${headers})
  execute_process(COMMAND ${CXX} ${flags} -x c++ ${h} RESULT_VARIABLE rc ERROR_VARIABLE err OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0 OR NOT err STREQUAL "")
    file(RELATIVE_PATH rel ${SOURCE_DIR} ${h})
    string(APPEND failed "\n${rel}:\n${err}")
  endif()
endforeach()
if(failed)
  message(FATAL_ERROR "headers compile: core's public headers do not compile cleanly with ${CXX}:${failed}")
endif()
list(LENGTH headers n)
message(STATUS "headers compile: ${n} headers of core compile with ${CXX}")
