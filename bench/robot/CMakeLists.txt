# Benchmark of the executor (docs/robot.md): 水 learnt once, then written by the mujoco-arm plugin
# --reps times; JSON lines on stdout. Built only where the plugin is (MuJoCo found).
if(NOT TARGET mujoco-arm)
  return()
endif()
add_executable(robot_bench robot_bench.cpp)
target_link_libraries(robot_bench PRIVATE inklearn_bench_pipeline CLI11::CLI11)
target_include_directories(robot_bench PRIVATE ${PROJECT_SOURCE_DIR}/bench/pipeline)  # run_support.hpp
foreach(plugin hanzi-strokes fgmm fgmr dmp brush iqa mujoco-arm)
  if(TARGET ${plugin})
    add_dependencies(robot_bench ${plugin})
  endif()
endforeach()
