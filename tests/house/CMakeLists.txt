# House rules that a test can check (docs/architecture.md, "Dependency rule" and "ABI version").
add_test(NAME house.dependency_rule
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/dependency_rule.cmake)
add_test(NAME house.abi_lock
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/abi_lock.cmake)
set_tests_properties(house.dependency_rule house.abi_lock PROPERTIES LABELS unit)

# core's headers with clang as well (an out-of-tree plugin may be built with it); skipped where
# clang is not installed (scripts/setup-deps.sh installs clang-14 for the fuzz targets).
find_program(INKLEARN_CLANGXX NAMES clang++-14 clang++)
if(INKLEARN_CLANGXX)
  get_target_property(_eigen_inc Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  get_target_property(_json_inc nlohmann_json::nlohmann_json INTERFACE_INCLUDE_DIRECTORIES)
  add_test(NAME house.headers_compile
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DBINARY_DIR=${PROJECT_BINARY_DIR}/core
            -DCXX=${INKLEARN_CLANGXX} "-DINCLUDES=${_eigen_inc};${_json_inc}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/headers_compile.cmake)
  set_tests_properties(house.headers_compile PROPERTIES LABELS unit)
else()
  message(STATUS "house.headers_compile: no clang++ found, the test is left out")
endif()
