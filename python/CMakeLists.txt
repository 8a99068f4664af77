# Package "python": the Python module `inklearn` (docs/python.md). The compiled part
# `_inklearn` (pybind11, src/*.cpp) links core and the host library; the pure-Python part
# (inklearn/*.py: the scikit-learn style estimators) is copied next to it, so that
# PYTHONPATH=<build>/python makes `import inklearn` work from the build tree.
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "INKLEARN_BUILD_PYTHON is ON but pybind11 was not found (Debian: pybind11-dev python3-dev)")
endif()
set(INKLEARN_PYTHON_DIR ${CMAKE_BINARY_DIR}/python/inklearn)

file(GLOB INKLEARN_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
# NO_EXTRAS: no link-time optimisation (it only lengthens the link; the work is in core and plugins).
pybind11_add_module(inklearn_python MODULE NO_EXTRAS ${INKLEARN_PYTHON_SOURCES})
target_link_libraries(inklearn_python PRIVATE inklearn_host_lib inklearn_core)
target_include_directories(inklearn_python PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# The core library is found relative to the module: <build>/lib from <build>/python/inklearn, and
# inklearn/_lib where setup.py bundles it, so the same file works in the build tree and installed.
set_target_properties(inklearn_python PROPERTIES OUTPUT_NAME _inklearn LIBRARY_OUTPUT_DIRECTORY ${INKLEARN_PYTHON_DIR}
  BUILD_RPATH_USE_ORIGIN ON BUILD_RPATH "$ORIGIN/_lib")
# The module is of no use without the plugins (and the tests run the inklearn program too).
get_property(inklearn_python_plugins GLOBAL PROPERTY INKLEARN_PLUGIN_TARGETS)
add_dependencies(inklearn_python ${inklearn_python_plugins} inklearn)

# The pure-Python files, and _build.py with the build's plugin folder (the module's default).
file(GLOB INKLEARN_PYTHON_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/inklearn/*.py)
foreach(py ${INKLEARN_PYTHON_FILES})
  get_filename_component(py_name ${py} NAME)
  configure_file(${py} ${INKLEARN_PYTHON_DIR}/${py_name} COPYONLY)
endforeach()
file(CONFIGURE OUTPUT ${INKLEARN_PYTHON_DIR}/_build.py @ONLY CONTENT
  "\"\"\"Written by CMake: where this build keeps its plugins and its inklearn program.\"\"\"
PLUGIN_DIR = \"@INKLEARN_PLUGIN_DIR@\"
PROGRAM = \"@CMAKE_BINARY_DIR@/bin/inklearn\"
VERSION = \"@PROJECT_VERSION@\"
")

if(INKLEARN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
