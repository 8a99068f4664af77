cmake_minimum_required(VERSION 3.25)
project(inklearn VERSION 0.1.0 LANGUAGES CXX)

# ---- Global policy: set once here, never in packages ---------------------------------------
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_CXX_VISIBILITY_PRESET hidden)
set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
option(INKLEARN_WERROR "Treat warnings as errors (scripts/build.sh turns it on for every build)" OFF)
option(INKLEARN_BUILD_TESTS "Build the Catch2 test suites" ON)
option(INKLEARN_BUILD_BENCH "Build the benchmarks in bench/" ON)
# Unity builds: every target compiles its sources in batches of up to 16 as one translation unit,
# so Eigen, nlohmann-json and Catch2 are parsed, and their templates instantiated, once a batch
# instead of once a file: a cold build in about half the CPU time. Off: one translation unit per
# source file (quicker rebuilds while editing one file; docs/contributing.md).
option(INKLEARN_UNITY_BUILD "Compile each target's sources in batches (unity build)" ON)
set(CMAKE_UNITY_BUILD ${INKLEARN_UNITY_BUILD})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 16)
# Python bindings (python/): on by default when pybind11 and Python 3 headers are found.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, with numpy (a python3 on PATH may lack it)
endif()
find_package(Python3 3.8 COMPONENTS Interpreter Development.Module QUIET)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
option(INKLEARN_BUILD_PYTHON "Build the Python module inklearn into build/python" ${pybind11_FOUND})
# -Wno-restrict: GCC 12 false positive in std::string concatenation at -O2 (GCC bug 105329).
add_compile_options(-Wall -Wextra $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict> $<$<BOOL:${INKLEARN_WERROR}>:-Werror>)

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Build tree mirrors the install tree: bin/inklearn finds plugins in ../lib/inklearn/plugins.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(INKLEARN_PLUGIN_DIR ${CMAKE_BINARY_DIR}/lib/inklearn/plugins)
set(INKLEARN_PLUGIN_INSTALL_DIR lib/inklearn/plugins)

# ---- Third-party packages, found once ------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.11 REQUIRED)
find_package(Boost 1.74 REQUIRED COMPONENTS filesystem)
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc imgcodecs ximgproc)
find_package(Ceres 2.1 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(TBB REQUIRED)
find_package(Threads REQUIRED)
find_path(VALIJSON_INCLUDE_DIR valijson/validator.hpp REQUIRED)
find_path(MATIO_INCLUDE_DIR matio.h REQUIRED)
find_library(MATIO_LIBRARY matio REQUIRED)
find_package(ZLIB REQUIRED)  # the .mat layout check inflates compressed variables itself

if(INKLEARN_BUILD_TESTS)
  find_package(Catch2 2.13 REQUIRED)
  list(APPEND CMAKE_MODULE_PATH ${Catch2_DIR})
  include(Catch)
  enable_testing()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(InklearnPlugin)
include(InklearnTest)

add_subdirectory(core)
add_subdirectory(libs)
add_subdirectory(plugins)
add_subdirectory(host)
# "inklearn_app": the program and every plugin, what scripts/demo.sh builds (no tests, no benchmarks).
get_property(inklearn_plugin_targets GLOBAL PROPERTY INKLEARN_PLUGIN_TARGETS)
add_custom_target(inklearn_app DEPENDS inklearn ${inklearn_plugin_targets})
if(INKLEARN_BUILD_PYTHON)
  add_subdirectory(python)
endif()
if(INKLEARN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(INKLEARN_BUILD_BENCH)
  add_subdirectory(bench)
endif()
