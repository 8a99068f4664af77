# House rules that a test can check (docs/architecture.md, "Dependency rule" and "ABI version").
add_test(NAME house.dependency_rule
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/dependency_rule.cmake)
add_test(NAME house.abi_lock
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/abi_lock.cmake)
set_tests_properties(house.dependency_rule house.abi_lock PROPERTIES LABELS unit)
