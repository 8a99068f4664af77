# Plugin "mujoco-arm" (executor kind): a simulated arm writes with a compliant brush (docs/robot.md).
# MuJoCo is optional: without it the plugin is not built (the configure step says why). Debian's
# CMake package config of MuJoCo 2.2.2 is broken (it wants a missing qhull include folder and
# OpenGL dev files), so the header and library are found directly.
find_path(MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
find_library(MUJOCO_LIBRARY mujoco)
if(NOT MUJOCO_INCLUDE_DIR OR NOT MUJOCO_LIBRARY)
  message(STATUS "inklearn: MuJoCo not found (mujoco/mujoco.h, libmujoco): the mujoco-arm executor plugin is not "
                 "built; install libmujoco-dev (scripts/setup-deps.sh) to build it")
  return()
endif()
message(STATUS "inklearn: mujoco-arm plugin with MuJoCo ${MUJOCO_LIBRARY}")

file(READ ${CMAKE_CURRENT_SOURCE_DIR}/model/arm.xml ARM_XML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/model/arm.xml)
configure_file(src/arm_model.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/arm_model.cpp @ONLY)

# The arm engine (everything but the plugin entry point), shared by the plugin and its tests.
add_library(inklearn_mujoco_arm_engine STATIC src/mujoco_adapter.cpp src/arm.cpp src/writer.cpp src/ink.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/arm_model.cpp)
set_target_properties(inklearn_mujoco_arm_engine PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(inklearn_mujoco_arm_engine PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src
  PRIVATE ${MUJOCO_INCLUDE_DIR})
target_link_libraries(inklearn_mujoco_arm_engine PUBLIC inklearn_core PRIVATE ${MUJOCO_LIBRARY})

inklearn_add_plugin(mujoco-arm SOURCES src/plugin.cpp LIBS inklearn_mujoco_arm_engine)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(mujoco_arm_tests SOURCES tests/arm_test.cpp tests/executor_test.cpp
    LIBS inklearn_mujoco_arm_engine)
  target_compile_definitions(mujoco_arm_tests PRIVATE INKLEARN_ARM_XML="${CMAKE_CURRENT_SOURCE_DIR}/model/arm.xml")
  add_dependencies(mujoco_arm_tests mujoco-arm brush)
endif()
