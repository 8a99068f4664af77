# End-to-end cases of the executor (docs/robot.md): 水 written by the simulated arm, bad
# placements and models, and a study comparing simulated and executed writing.
#   cmake -DCASE=<case> -DINKLEARN=<bin> -DPNG_CHECK=<bin> -DSOURCE_DIR=<src> -DWORK=<dir> -P robot_driver.cmake
# Registered only when the mujoco-arm plugin is built (MuJoCo found). FATAL_ERROR = failure.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/helpers.cmake)
set(HANZI ${SOURCE_DIR}/tests/data/hanzi)

# expect_true(<file> <path>...): the JSON value at the path is true.
function(expect_true file)
  json_get(v ${file} ${ARGN})
  if(NOT v STREQUAL "ON")
    string(REPLACE ";" "/" path "${ARGN}")
    message(FATAL_ERROR "${file}: ${path} = ${v}, expected true")
  endif()
endfunction()

if(CASE STREQUAL "robot_water")  # 水 by the arm: the bounds of docs/robot.md
  set(out ${WORK}/results)
  inklearn(r run ${SOURCE_DIR}/configs/water-robot.json --out ${out} -q)
  expect_ok(r)
  expect_files(${out} executed.png executed_generalised.png executed/executed.json executed/executed_steps.csv
               executed/executed_generalised.json executed/executed_generalised_steps.csv executed/press_test.csv
               figures/executed_path.png figures/executed_joints.png figures/executed_generalised_path.png)
  expect_valid(${out}/summary.json character-summary)
  expect_valid(${out}/metrics.json character-metrics)
  expect_png(${out}/figures/executed_path.png 900 800 4)
  expect_png(${out}/figures/executed_joints.png 900 1596 3)
  # 256 px on 12 cm paper: 0.469 mm/px.
  expect_number(${out}/summary.json LESS 1.0 execution tracking_rmse_mm)
  expect_number(${out}/summary.json GREATER_EQUAL 0.99 execution contact_fraction)
  expect_true(${out}/summary.json execution within_joint_limits)
  expect_true(${out}/summary.json execution within_velocity_limits)
  expect_true(${out}/summary.json execution contact_held)
  expect_number(${out}/executed/executed_generalised.json LESS 1.0 tracking_rmse_mm)
  expect_number(${out}/executed/executed_generalised.json GREATER_EQUAL 0.99 contact_fraction)
  # SSIM of executed.png to the demonstration within 0.05 of simulated.png's.
  json_get(sim ${out}/metrics.json image ssim value)
  json_get(exe ${out}/metrics.json executed image ssim value)
  if(NOT sim MATCHES "^0\\.[0-9][0-9][0-9]" OR NOT exe MATCHES "^0\\.[0-9][0-9][0-9]")
    message(FATAL_ERROR "SSIM not in (0, 1): simulated ${sim}, executed ${exe}")
  endif()
  # CMake has no floating point: compare in thousandths.
  string(REGEX REPLACE "^0\\.([0-9][0-9][0-9]).*" "\\1" s3 "${sim}")
  string(REGEX REPLACE "^0\\.([0-9][0-9][0-9]).*" "\\1" e3 "${exe}")
  math(EXPR gap "${s3} - ${e3}")
  message(STATUS "SSIM simulated ${sim}, executed ${exe} (gap ${gap} / 1000)")
  if(gap GREATER 50 OR gap LESS -50)
    message(FATAL_ERROR "SSIM of executed.png (${exe}) is not within 0.05 of simulated.png's (${sim})")
  endif()
  file(STRINGS ${out}/executed/executed_steps.csv header LIMIT_COUNT 1)
  if(NOT header MATCHES "^t,stroke,x,y,z,qw,qx,qy,qz,u,v,target_u,target_v,pressure,width,contact,j1,")
    message(FATAL_ERROR "executed_steps.csv header: ${header}")
  endif()

elseif(CASE STREQUAL "robot_bad_inputs")  # a clear error, non-zero exit, no results folder
  file(READ ${SOURCE_DIR}/configs/water-robot.json base)
  string(JSON base SET "${base}" data "{\"hanzi_dir\": \"${HANZI}\", \"character\": \"6c34\"}")
  string(JSON base SET "${base}" outputs figures "false")
  string(JSON base SET "${base}" metrics "[\"ssim\"]")
  file(WRITE ${WORK}/corrupt.xml "<mujoco><worldbody><body name='a'><geom size='1'/></worldbody>")
  foreach(item "far|character;execution;paper;centre_mm|[1300, 0]|cannot reach the paper"
               "off_paper|character;generalise;centre|[-100, -100]|leaves the paper"
               "corrupt_mjcf|executor;params|{\"model\": \"${WORK}/corrupt.xml\"}|MuJoCo cannot load"
               "param|executor;params|{\"spread_deg\": 100}|/executor/params/spread_deg")
    patched_case("${item}" "${base}" name doc needle)
    file(WRITE ${WORK}/${name}.json "${doc}")
    inklearn(r run ${WORK}/${name}.json --out ${WORK}/out-${name} -q)
    expect_fail(r "${needle}")
    expect_no_results(${WORK}/out-${name})
  endforeach()

elseif(CASE STREQUAL "robot_study")  # the executor as a variant: simulated against executed writing
  file(WRITE ${WORK}/study.json "{\"schema_version\": 1, \"name\": \"arm\", \"base\": \"${SOURCE_DIR}/configs/default.json\",
  \"data\": \"${HANZI}\", \"items\": [\"水\"], \"metrics\": [\"psnr\", \"ssim\"],
  \"variants\": [{\"name\": \"simulated\", \"patch\": {\"outputs\": {\"figures\": false}}},
                 {\"name\": \"arm\", \"base\": \"simulated\", \"patch\": {\"executor\": {\"plugin\": \"mujoco-arm\"},
                  \"character\": {\"execution\": {\"generalised\": false}}}}]}\n")
  inklearn(r bench ${WORK}/study.json --out ${WORK}/study --jobs 2)
  expect_ok(r)
  set(runs ${WORK}/study/runs/6c34)
  expect_files(${runs}/arm/seed-1 executed.png summary.json)
  if(EXISTS ${runs}/simulated/seed-1/executed.png)
    message(FATAL_ERROR "the simulated variant has an executed.png")
  endif()
  # The arm variant is scored on executed.png: its study row holds the executed metrics.
  json_get(exe ${runs}/arm/seed-1/summary.json executed_metrics ssim)
  string(SUBSTRING "${exe}" 0 8 exe)  # CMake prints 17 digits, the study 16
  file(STRINGS ${WORK}/study/runs.jsonl rows REGEX "\"variant\":\"arm\"")
  string(FIND "${rows}" "\"ssim\":${exe}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "the study's rows do not hold the arm's executed SSIM ${exe}:\n${rows}")
  endif()
  file(READ ${WORK}/study/summary.md md)
  foreach(needle "| simulated" "| arm" "runs: 2 ok, 0 failed")
    string(FIND "${md}" "${needle}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "summary.md lacks '${needle}':\n${md}")
    endif()
  endforeach()

else()
  message(FATAL_ERROR "unknown e2e case '${CASE}'")
endif()
