# End-to-end driver: cmake -DCASE=<case> -DINKLEARN=<bin> -DFIXTURES=<bin> -DPNG_CHECK=<bin>
#                          -DSOURCE_DIR=<src> -DWORK=<scratch folder> -P driver.cmake
# Runs the real `inklearn` program and checks its outputs; FATAL_ERROR = test failure, a line
# "E2E-SKIP: ..." = skipped (the LASA data is missing). Each case takes a few seconds.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

include(${CMAKE_CURRENT_LIST_DIR}/helpers.cmake)

# The LASA folder the example configs resolve to, or skip.
function(require_lasa shape)
  set(dir "$ENV{INKLEARN_LASA_DIR}")
  if(dir STREQUAL "")
    set(up ${SOURCE_DIR})
    while(NOT EXISTS ${up}/shared/data/lasa/mat AND NOT up STREQUAL "/")
      get_filename_component(up ${up} DIRECTORY)
    endwhile()
    set(dir ${up}/shared/data/lasa/mat)
  endif()
  if(NOT EXISTS ${dir}/${shape}.mat)
    message("E2E-SKIP: no LASA data (${dir}/${shape}.mat); set INKLEARN_LASA_DIR or put it in ../shared/data/lasa/mat")
    return()
  endif()
  set(lasa_found TRUE PARENT_SCOPE)
endfunction()

# A config for the fixture folder WORK/data (written by inklearn_lasa_fixtures).
function(fixture_config file shapes lasa_dir)
  file(WRITE ${file} "{\"schema_version\": 1, \"pipeline\": \"lasa\", \"data\": {\"lasa_dir\": \"${lasa_dir}\", \"shapes\": ${shapes}},
  \"mixture\": {\"plugin\": \"gmm\", \"params\": {\"components\": 4}}, \"regressor\": {\"plugin\": \"gmr\"},
  \"primitive\": {\"plugin\": \"dmp\"}, \"lasa\": {\"steps\": 200}, \"outputs\": {\"figure\": false}}\n")
endfunction()

# ---- cases ----------------------------------------------------------------------------------
# One LASA example config: outputs exist, documents validate, metrics within the bounds of
# docs/configs.md ("Measured results"): GMR-mean RMSE to the demo mean, 3-sigma tube fraction,
# DMP reproduction of the GMR mean, generalised rollout reaching the goal.
function(lasa_case config shape rmse_bound)
  require_lasa(${shape})
  if(NOT lasa_found)
    return()
  endif()
  set(out ${WORK}/results)
  inklearn(r run ${SOURCE_DIR}/configs/${config} --out ${out} -q)
  expect_ok(r)
  expect_files(${out} config.resolved.json summary.json ${shape}/gmr.csv ${shape}/dmp_reproduction.csv
               ${shape}/dmp_generalised.csv ${shape}/metrics.json ${shape}/mixture.json ${shape}/figure.png)
  expect_valid(${out}/config.resolved.json resolved-config)
  expect_valid(${out}/summary.json lasa-summary)
  expect_valid(${out}/${shape}/metrics.json lasa-metrics)
  expect_valid(${out}/${shape}/mixture.json fit-result)
  file(STRINGS ${out}/${shape}/gmr.csv gmr_lines)
  list(LENGTH gmr_lines n)
  list(GET gmr_lines 0 header)
  if(NOT n EQUAL 1001 OR NOT header STREQUAL "t,x,y,cov_xx,cov_xy,cov_yy")
    message(FATAL_ERROR "gmr.csv: ${n} lines, header '${header}'")
  endif()
  set(m ${out}/${shape}/metrics.json)
  expect_number(${m} LESS ${rmse_bound} gmr to_demo_mean rmse)
  expect_number(${m} LESS 1.0 gmr to_demo_mean dtw_mean)
  expect_number(${m} GREATER_EQUAL 0.95 gmr tube_3sigma_fraction)
  expect_number(${m} LESS ${rmse_bound} dmp_reproduction to_demo_mean rmse)
  expect_number(${m} LESS 0.5 dmp_reproduction to_gmr rmse)
  expect_number(${m} LESS 0.25 dmp_generalised goal_error)
endfunction()

if(CASE STREQUAL "lasa_cshape")
  lasa_case(lasa-cshape.json CShape 1.5)
elseif(CASE STREQUAL "lasa_sshape")
  lasa_case(lasa-sshape.json Sshape 1.5)

elseif(CASE STREQUAL "lasa_synthetic")  # the whole pipeline without the LASA data
  execute_process(COMMAND ${FIXTURES} ${WORK}/data RESULT_VARIABLE rc)
  fixture_config(${WORK}/synthetic.json "[\"Synthetic\", \"Synthetic2\"]" data)
  inklearn(r run ${WORK}/synthetic.json --out ${WORK}/results)
  expect_ok(r)
  expect_files(${WORK}/results config.resolved.json summary.json Synthetic/metrics.json Synthetic/gmr.csv
               Synthetic2/metrics.json Synthetic2/dmp_generalised.csv)
  expect_valid(${WORK}/results/summary.json lasa-summary)
  json_get(second ${WORK}/results/summary.json shapes 1 shape)
  json_get(demos ${WORK}/results/Synthetic2/metrics.json demos)
  if(NOT second STREQUAL "Synthetic2" OR NOT demos EQUAL 5)
    message(FATAL_ERROR "summary.json: second shape '${second}', Synthetic2 has ${demos} demos")
  endif()
  if(EXISTS ${WORK}/results/Synthetic/figure.png)
    message(FATAL_ERROR "outputs.figure is false, but figure.png was written")
  endif()
  string(FIND "${r_err}" "[lasa]" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "no progress lines on stderr: ${r_err}")
  endif()
  expect_number(${WORK}/results/Synthetic/metrics.json LESS 1.0 gmr to_demo_mean rmse)
  # An existing results folder is not replaced without --force, and is left intact.
  inklearn(again run ${WORK}/synthetic.json --out ${WORK}/results -q)
  expect_fail(again "already exists" "--force")
  expect_files(${WORK}/results summary.json)

elseif(CASE STREQUAL "bad_data")  # clear error, non-zero exit, no results folder
  execute_process(COMMAND ${FIXTURES} ${WORK}/data RESULT_VARIABLE rc)
  foreach(item "NoDemos|no variable 'demos'" "NanDemo|not finite" "OneDemo|at least 2" "NotMat|not a readable MATLAB"
               "HugeCell|variable 'demos' declares 1 x 350000000 cells" "Nope|unknown shape 'Nope'")
    string(REPLACE "|" ";" item "${item}")
    list(GET item 0 shape)
    list(GET item 1 needle)
    fixture_config(${WORK}/${shape}.json "[\"${shape}\"]" data)
    inklearn(r run ${WORK}/${shape}.json --out ${WORK}/out-${shape} -q)
    expect_fail(r "${needle}")
    expect_no_results(${WORK}/out-${shape})
  endforeach()
  expect_fail(r "available shapes: HugeCell NanDemo NoDemos NotMat OneDemo Synthetic Synthetic2")
  fixture_config(${WORK}/nodir.json "[\"Synthetic\"]" missing-folder)
  inklearn(r run ${WORK}/nodir.json --out ${WORK}/out-nodir -q)
  expect_fail(r "/data/lasa_dir" "missing-folder" "does not exist")
  expect_no_results(${WORK}/out-nodir)

elseif(CASE STREQUAL "fit_csv")
  inklearn(r fit --plugin gmm --data ${SOURCE_DIR}/tests/e2e/data/points.csv --param components=3
           --param max_iter=200 --seed 3 --out ${WORK}/fit -q)
  expect_ok(r)
  expect_valid(${WORK}/fit/mixture.json fit-result)
  json_get(k ${WORK}/fit/mixture.json mixture components)
  string(JSON k LENGTH "${k}")
  json_get(converged ${WORK}/fit/mixture.json converged)
  json_get(samples ${WORK}/fit/mixture.json data samples)
  if(NOT k EQUAL 3 OR NOT converged STREQUAL "ON" OR NOT samples EQUAL 300)
    message(FATAL_ERROR "mixture.json: ${k} components, converged ${converged}, ${samples} samples")
  endif()
  file(GLOB pngs ${WORK}/fit/*.png)
  if(pngs)
    message(FATAL_ERROR "figures written without --figures: ${pngs}")
  endif()
  file(WRITE ${WORK}/ragged.csv "x,y\n1,2\n3\n")
  inklearn(r fit --plugin gmm --data ${WORK}/ragged.csv --out ${WORK}/fit-ragged -q)
  expect_fail(r "ragged.csv:3" "ragged row")
  expect_no_results(${WORK}/fit-ragged)
  inklearn(r fit --plugin gmm --data ${SOURCE_DIR}/tests/e2e/data/points.csv --param tolx=1 --out ${WORK}/fit-param -q)
  expect_fail(r "--param/tolx: unknown parameter")
  expect_no_results(${WORK}/fit-param)

elseif(CASE STREQUAL "fit_figures")  # inklearn fit --figures (docs/curved-mixtures.md, "Figures")
  inklearn(r fit --plugin fgmm --data ${SOURCE_DIR}/tests/e2e/data/points.csv --param components=3 --seed 3
           --figures --out ${WORK}/fit -q)
  expect_ok(r)
  expect_valid(${WORK}/fit/mixture.json fit-result)
  foreach(f components.png em_trace.png)
    string(FIND "${r_out}" "figure: ${WORK}/fit/${f}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "stdout does not name ${f}:\n${r_out}")
    endif()
  endforeach()
  # Chromatic colours (inklearn_png_check): 3 components' samples, bands and outlines (15
  # measured); the trace's curve (the frame, grid and text are gray).
  expect_png(${WORK}/fit/components.png 800 700 6)
  expect_png(${WORK}/fit/em_trace.png 800 500 1)
  # 4-D points (x, y, x, y; gmm's reg_covar keeps the covariances regular): the trace, and a
  # stated reason for the missing components figure.
  file(STRINGS ${SOURCE_DIR}/tests/e2e/data/points.csv rows)
  list(POP_FRONT rows)
  set(text "x,y,x2,y2\n")
  foreach(row ${rows})
    string(APPEND text "${row},${row}\n")
  endforeach()
  file(WRITE ${WORK}/points4.csv "${text}")
  inklearn(r fit --plugin gmm --data ${WORK}/points4.csv --param components=3 --figures --out ${WORK}/fit4 -q)
  expect_ok(r)
  string(FIND "${r_out}" "note: components.png left out: the points are 4-D" at)
  if(at EQUAL -1 OR EXISTS ${WORK}/fit4/components.png)
    message(FATAL_ERROR "4-D points: no stated reason for the missing components figure:\n${r_out}")
  endif()
  expect_png(${WORK}/fit4/em_trace.png 800 500 1)
  # A failed fit leaves no figures behind either.
  inklearn(r fit --plugin fgmm --data ${WORK}/points4.csv --figures --out ${WORK}/fit-bad -q)
  expect_fail(r "got 4 columns")
  expect_no_results(${WORK}/fit-bad)

elseif(CASE STREQUAL "validate_configs")
  file(GLOB configs ${SOURCE_DIR}/configs/*.json)
  inklearn(p plugins)
  foreach(c ${configs})
    file(READ ${c} text)
    if(text MATCHES "mujoco-arm" AND NOT p_out MATCHES "mujoco-arm")  # built only with MuJoCo
      message(STATUS "${c}: not validated, this build has no mujoco-arm plugin (no MuJoCo)")
      continue()
    endif()
    inklearn(r validate ${c})
    # Configs over data that is not in the repository are checked when the data is there: LASA
    # (never redistributed) and the installed hanzi-writer-data package (scripts/setup-hanzi.sh).
    if(NOT r_rc STREQUAL "0" AND r_err MATCHES "cannot find the LASA data|hanzi-writer-data package is not installed")
      message(STATUS "not validated without its data: ${c}")
      continue()
    endif()
    expect_ok(r)
  endforeach()
  file(READ ${SOURCE_DIR}/configs/lasa-cshape.json base)
  foreach(item "typo|lasa;generalise;start_ofset|[1, 2]|/lasa/generalise/start_ofset: unknown key"
               "type|lasa;steps|\"many\"|/lasa/steps: Value type not permitted"
               "range|lasa;steps|3|/lasa/steps: Expected number greater than or equal to 10"
               "param_range|mixture;params;components|0|/mixture/params/components"
               "param_typo|mixture;params;tolx|1|/mixture/params/tolx: unknown parameter 'tolx'"
               "plugin|mixture;plugin|\"gmx\"|/mixture/plugin: unknown plugin 'gmx'"
               "kind|mixture;plugin|\"dmp\"|/mixture/plugin: plugin 'dmp' is a movement-primitive plugin")
    patched_case("${item}" "${base}" name doc needle)
    file(WRITE ${WORK}/bad-${name}.json "${doc}")
    inklearn(r validate ${WORK}/bad-${name}.json)
    expect_fail(r "${needle}")
  endforeach()
  file(WRITE ${WORK}/bad-json.json "{\"schema_version\": 1,")
  inklearn(r validate ${WORK}/bad-json.json)
  expect_fail(r "bad-json.json: not valid JSON")

elseif(CASE STREQUAL "plugins_json")
  inklearn(r plugins --json)
  expect_ok(r)
  string(JSON n LENGTH "${r_out}" plugins)
  set(found "")
  math(EXPR last "${n} - 1")
  foreach(i RANGE ${last})
    string(JSON id GET "${r_out}" plugins ${i} id)
    string(JSON kind GET "${r_out}" plugins ${i} kind)
    list(APPEND found "${id}=${kind}")
  endforeach()
  foreach(want "gmm=mixture-model" "gmr=regressor" "dmp=movement-primitive")
    if(NOT want IN_LIST found)
      message(FATAL_ERROR "plugins --json lacks ${want}; found ${found}")
    endif()
  endforeach()
  inklearn(d describe gmm)
  expect_ok(d)
  string(FIND "${d_out}" "reg_covar" at)
  inklearn(s schema gmm)
  expect_ok(s)
  string(JSON additional GET "${s_out}" additionalProperties)
  if(at EQUAL -1 OR NOT additional STREQUAL "OFF")
    message(FATAL_ERROR "describe/schema gmm: unexpected output\n${d_out}\n${s_out}")
  endif()
  # A command that touches no image leaves OpenCV's image codecs (and the ~120 libraries they
  # bring) unloaded: they are opened at the first image read or written (host/src/io/codecs.hpp).
  execute_process(COMMAND ${CMAKE_COMMAND} -E env LD_DEBUG=libs ${INKLEARN} plugins
    RESULT_VARIABLE rc OUTPUT_QUIET ERROR_VARIABLE loaded)
  string(FIND "${loaded}" "libopencv_imgcodecs" codecs_at)
  string(FIND "${loaded}" "libinklearn_core" core_at)
  if(NOT rc EQUAL 0 OR core_at EQUAL -1 OR NOT codecs_at EQUAL -1)
    message(FATAL_ERROR "inklearn plugins (rc ${rc}) loaded OpenCV's image codecs, or LD_DEBUG showed nothing")
  endif()

else()
  message(FATAL_ERROR "unknown e2e case '${CASE}'")
endif()
