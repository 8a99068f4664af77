# The pytest suite of the Python module (Debian python3-pytest), one CTest test per file, run by
# the interpreter the module was built for with PYTHONPATH=<build>/python.
file(GLOB INKLEARN_PYTEST_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${INKLEARN_PYTEST_FILES})
  get_filename_component(test_name ${test_file} NAME_WE)
  add_test(NAME python.${test_name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR})
  inklearn_test_timeout(600 python.${test_name})
  set_tests_properties(python.${test_name} PROPERTIES LABELS python
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;INKLEARN_PROGRAM=$<TARGET_FILE:inklearn>;OMP_NUM_THREADS=1;PYTHONDONTWRITEBYTECODE=1")
endforeach()
