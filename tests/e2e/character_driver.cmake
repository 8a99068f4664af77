# End-to-end cases of the character pipeline (docs/character-pipeline.md):
#   cmake -DCASE=<case> -DINKLEARN=<bin> -DCHECK=<inklearn_character_check> -DPNG_CHECK=<inklearn_png_check>
#         -DSOURCE_DIR=<src> -DWORK=<scratch folder> -P character_driver.cmake
# Runs `inklearn run` on the example configs and on bad inputs; the outputs are checked by
# inklearn_character_check, which recomputes the ink IoUs and DMP end points from the files.
# FATAL_ERROR = failure. Each case takes a few seconds; the data is committed (tests/data/hanzi).
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
include(${CMAKE_CURRENT_LIST_DIR}/helpers.cmake)
set(HANZI ${SOURCE_DIR}/tests/data/hanzi)

# check_results(<dir> <min ink IoU> <min half-size ink IoU>): recomputed by the checker; every DMP
# reproduction must end within 0.5 % of its stroke's length of the learnt end point.
function(check_results dir min_iou min_half)
  execute_process(COMMAND ${CHECK} check ${dir} --min-iou ${min_iou} --min-half-iou ${min_half} --max-end-error 0.005
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}${err}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${dir}: the outputs miss a bound:\n${out}${err}")
  endif()
endfunction()

# run_config(<config file> <results dir> <min ink IoU> <min half IoU>): a full run with every output.
function(run_config config out min_iou min_half)
  inklearn(r run ${config} --out ${out} -q)
  expect_ok(r)
  expect_files(${out} config.resolved.json summary.json metrics.json demonstration.png simulated.png generalised.png
               generalised_reference.png figures/time_encoding.png figures/x_y_time.png figures/generalisation.png
               figures/components.png figures/em_trace.png strokes/01/samples.csv strokes/01/learnt.csv strokes/01/reproduction.csv
               strokes/01/generalised.csv strokes/01/mixture.json strokes/01/stroke.json)
  expect_valid(${out}/config.resolved.json resolved-config)
  expect_valid(${out}/summary.json character-summary)
  expect_valid(${out}/metrics.json character-metrics)
  expect_valid(${out}/strokes/01/stroke.json character-stroke)
  expect_valid(${out}/strokes/01/mixture.json fit-result)
  file(STRINGS ${out}/strokes/01/learnt.csv lines LIMIT_COUNT 1)
  if(NOT lines STREQUAL "t,u,v,cov_uu,cov_uv,cov_vv")
    message(FATAL_ERROR "learnt.csv header: '${lines}'")
  endif()
  file(GLOB_RECURSE csvs ${out}/*.csv)
  foreach(csv ${csvs})
    file(READ ${csv} text)
    if(text MATCHES "nan|inf")
      message(FATAL_ERROR "${csv} holds a non-finite number")
    endif()
  endforeach()
  expect_number(${out}/summary.json GREATER_EQUAL ${min_iou} metrics ink_iou)
  expect_number(${out}/metrics.json LESS 0.005 dmp max_relative_error)
  expect_number(${out}/summary.json GREATER 0 stage_seconds learning)
  check_results(${out} ${min_iou} ${min_half})
endfunction()

# A config for one input (figures and the slow metrics off, for speed).
function(input_config file data extractor)
  file(WRITE ${file} "{\"schema_version\": 1, \"pipeline\": \"character\", \"data\": ${data},
  \"stroke_extractor\": {\"plugin\": \"${extractor}\"}, \"metrics\": [\"psnr\", \"ssim\"], \"outputs\": {\"figures\": false}}\n")
endfunction()

# ---- cases ----------------------------------------------------------------------------------
# 水 with each mixture plugin; the bounds are those of docs/character-pipeline.md ("Tests").
if(CASE STREQUAL "character_fgmm")
  run_config(${SOURCE_DIR}/configs/default.json ${WORK}/results 0.90 0.85)
  json_get(mixture ${WORK}/results/summary.json variant mixture)
  json_get(regressor ${WORK}/results/summary.json variant regressor)
  if(NOT mixture STREQUAL "fgmm" OR NOT regressor STREQUAL "fgmr")
    message(FATAL_ERROR "default.json ran ${mixture} + ${regressor}")
  endif()
  json_get(n ${WORK}/results/summary.json strokes learnt)
  json_get(psnr ${WORK}/results/metrics.json image psnr available)
  if(NOT n EQUAL 4 OR NOT psnr STREQUAL "ON")
    message(FATAL_ERROR "水: ${n} strokes learnt, psnr available: ${psnr}")
  endif()
  # figure_size 900 x 800; the trace is 3/4 as high. Components: 34 in 7 palette colours;
  # trace: one curve per stroke.
  expect_png(${WORK}/results/figures/components.png 900 800 14)
  expect_png(${WORK}/results/figures/em_trace.png 900 600 4)
elseif(CASE STREQUAL "character_gmm")
  run_config(${SOURCE_DIR}/configs/water-gmm-da.json ${WORK}/results 0.88 0.85)
elseif(CASE STREQUAL "character_acagmm")
  run_config(${SOURCE_DIR}/configs/water-acagmm-da.json ${WORK}/results 0.88 0.85)
elseif(CASE STREQUAL "character_fgmm_ceres")
  run_config(${SOURCE_DIR}/configs/water-fgmm-ceres-da.json ${WORK}/results 0.88 0.85)
elseif(CASE STREQUAL "character_skeleton")  # a plain image: strokes, order and direction from the skeleton
  run_config(${SOURCE_DIR}/configs/ukai-water-skeleton.json ${WORK}/results 0.88 0.85)
  json_get(n ${WORK}/results/summary.json strokes learnt)
  json_get(extractor ${WORK}/results/summary.json variant stroke_extractor)
  if(NOT n EQUAL 4 OR NOT extractor STREQUAL "skeleton")
    message(FATAL_ERROR "UKai 水: ${n} strokes learnt by ${extractor}")
  endif()

elseif(CASE STREQUAL "character_lxgw")  # 水 in LXGW WenKai: the prior registered to a font it was not drawn from
  run_config(${SOURCE_DIR}/configs/water-lxgw.json ${WORK}/results 0.80 0.75)
  json_get(n ${WORK}/results/summary.json strokes learnt)
  json_get(extractor ${WORK}/results/summary.json variant stroke_extractor)
  if(NOT n EQUAL 4 OR NOT extractor STREQUAL "prior-register")
    message(FATAL_ERROR "LXGW 水: ${n} strokes learnt by ${extractor}")
  endif()
  # The demonstration is the font's 水, not the folder's PNG render of the outlines.
  json_get(image ${WORK}/results/summary.json input image)
  if(NOT image STREQUAL "")
    message(FATAL_ERROR "LXGW 水: the demonstration was read from ${image}, not rendered in the font")
  endif()
  expect_number(${WORK}/results/metrics.json GREATER_EQUAL 0.88 image ssim value)
  expect_number(${WORK}/results/summary.json GREATER_EQUAL 0.72 extraction confidence score)
  expect_number(${WORK}/results/metrics.json EQUAL 1 strokes order_right)
  expect_number(${WORK}/results/metrics.json EQUAL 1 strokes direction_right)
  expect_png(${WORK}/results/figures/strokes.png 900 800 5)
  # The same image with the prior of another character (墨), and a prior without medians: refused.
  file(COPY ${WORK}/results/demonstration.png DESTINATION ${WORK}/in)
  input_config(${WORK}/wrong.json "{\"hanzi_dir\": \"${HANZI}\", \"character\": \"58a8\", \"image\": \"${WORK}/in/demonstration.png\"}" prior-register)
  inklearn(r run ${WORK}/wrong.json --out ${WORK}/wrong)
  expect_fail(r "does not")
  expect_no_results(${WORK}/wrong)
  file(WRITE ${WORK}/in/nomedians.json "{\"strokes\": [\"M 100 100 L 900 100 L 900 200 Z\"], \"medians\": []}")
  input_config(${WORK}/nomedians.json "{\"image\": \"${WORK}/in/demonstration.png\", \"stroke_data\": \"${WORK}/in/nomedians.json\"}" prior-register)
  inklearn(r run ${WORK}/nomedians.json --out ${WORK}/nomedians)
  expect_fail(r "median")
  expect_no_results(${WORK}/nomedians)

elseif(CASE STREQUAL "character_swaps")  # the whole run swapped by editing the config only
  file(READ ${SOURCE_DIR}/configs/default.json base)
  string(JSON base SET "${base}" data hanzi_dir "\"${HANZI}\"")
  string(JSON base SET "${base}" metrics "[\"psnr\"]")
  string(JSON base SET "${base}" outputs figures false)
  # name | JSON path | value | joint model | ink IoU bound (without deviation analysis fgmr's
  # along-axis covariance draws long ellipses at the stroke ends: a lower bound)
  foreach(item "gmm-fgmr|mixture|{\"plugin\": \"gmm\"}|timeline|0.85"
               "fgmm-gmr|regressor|{\"plugin\": \"gmr\", \"params\": {\"reg\": 0.01}}|posterior|0.85"
               "slices|regressor|{\"plugin\": \"gmr\", \"params\": {\"reg\": 0.01}}|time_slices|0.85"
               "no-da|character/deviation/enabled|false|timeline|0.75")
    string(REPLACE "|" ";" parts "${item}")
    list(GET parts 0 name)
    list(GET parts 1 path)
    list(GET parts 2 value)
    list(GET parts 3 model)
    list(GET parts 4 bound)
    string(REPLACE "/" ";" path "${path}")
    string(JSON doc SET "${base}" ${path} "${value}")
    if(name STREQUAL "slices")
      string(JSON doc SET "${doc}" character regression "{\"model\": \"time_slices\", \"em_iterations\": 10}")
    endif()
    file(WRITE ${WORK}/${name}.json "${doc}")
    inklearn(r run ${WORK}/${name}.json --out ${WORK}/out-${name} -q)
    expect_ok(r)
    expect_valid(${WORK}/out-${name}/summary.json character-summary)
    json_get(got ${WORK}/out-${name}/summary.json variant joint_model)
    if(NOT got STREQUAL model)
      message(FATAL_ERROR "${name}: joint model ${got}, expected ${model}")
    endif()
    expect_number(${WORK}/out-${name}/summary.json GREATER_EQUAL ${bound} metrics ink_iou)
  endforeach()
  json_get(da ${WORK}/out-no-da/summary.json variant deviation)
  if(EXISTS ${WORK}/out-no-da/strokes/01/regression.csv OR NOT da STREQUAL "OFF")
    message(FATAL_ERROR "no-da: deviation ${da}, or a regression.csv written beside learnt.csv")
  endif()

elseif(CASE STREQUAL "character_inputs")  # converted or rendered inputs run, with a note
  execute_process(COMMAND ${CHECK} fixtures ${WORK}/img ${HANZI}/6c34.png)
  foreach(item "colour|colour image converted to gray" "alpha|colour image with alpha converted to gray"
               "gray16|16-bit image (256x256) scaled to 8 bits")
    string(REPLACE "|" ";" item "${item}")
    list(GET item 0 name)
    list(GET item 1 note)
    input_config(${WORK}/${name}.json "{\"image\": \"img/${name}.png\", \"stroke_data\": \"${HANZI}/6c34.json\"}" hanzi-strokes)
    inklearn(r run ${WORK}/${name}.json --out ${WORK}/out-${name} -q)
    expect_ok(r)
    json_get(notes ${WORK}/out-${name}/summary.json input notes)
    string(FIND "${notes}" "${note}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "${name}: no note '${note}' in summary.json: ${notes}")
    endif()
    expect_number(${WORK}/out-${name}/summary.json GREATER_EQUAL 0.85 metrics ink_iou)
  endforeach()
  # Stroke data alone: the demonstration is rendered from the outlines; the character by itself.
  input_config(${WORK}/rendered.json "{\"stroke_data\": \"${HANZI}/5341.json\", \"render_size\": 128}" hanzi-strokes)
  inklearn(r run ${WORK}/rendered.json --out ${WORK}/out-rendered -q)
  expect_ok(r)
  json_get(width ${WORK}/out-rendered/summary.json input width)
  if(NOT width EQUAL 128)
    message(FATAL_ERROR "rendered input: width ${width}, expected 128")
  endif()
  input_config(${WORK}/utf8.json "{\"hanzi_dir\": \"${HANZI}\", \"character\": \"十\"}" hanzi-strokes)
  inklearn(r run ${WORK}/utf8.json --out ${WORK}/out-utf8 -q)
  expect_ok(r)
  json_get(image ${WORK}/out-utf8/summary.json input image)
  if(NOT image MATCHES "5341.png$")
    message(FATAL_ERROR "character 十 read '${image}'")
  endif()

elseif(CASE STREQUAL "character_bad_inputs")  # a clear error, non-zero exit and no results folder
  execute_process(COMMAND ${CHECK} fixtures ${WORK}/img ${HANZI}/6c34.png)
  set(water "\"stroke_data\": \"${HANZI}/6c34.json\"")
  foreach(item "missing|{\"image\": \"img/nope.png\", ${water}}|hanzi-strokes|/data/image|does not exist"
               "corrupt|{\"image\": \"img/corrupt.png\", ${water}}|hanzi-strokes|corrupt.png|cannot read the image"
               "blank|{\"image\": \"img/blank.png\", ${water}}|hanzi-strokes|no ink"
               "blank_skeleton|{\"image\": \"img/blank.png\"}|skeleton|no ink"
               "ink_1x1|{\"image\": \"img/ink_1x1.png\", ${water}}|hanzi-strokes|does not match the image"
               "ink_1x1_skeleton|{\"image\": \"img/ink_1x1.png\"}|skeleton|no ink"
               "one_pixel|{\"image\": \"img/one_pixel.png\"}|skeleton|no stroke has at least"
               "mismatch|{\"image\": \"${HANZI}/6c34.png\", \"stroke_data\": \"${HANZI}/4e00.json\"}|hanzi-strokes|does not match the image"
               "no_stroke_data|{\"image\": \"${HANZI}/6c34.png\"}|hanzi-strokes|skeleton"
               "unknown_char|{\"hanzi_dir\": \"${HANZI}\", \"character\": \"6c35\"}|hanzi-strokes|/data/character|no stroke data"
               "bad_char|{\"hanzi_dir\": \"${HANZI}\", \"character\": \"water\"}|hanzi-strokes|/data/character|single character")
    string(REPLACE "|" ";" item "${item}")
    list(GET item 0 name)
    list(GET item 1 data)
    list(GET item 2 extractor)
    list(SUBLIST item 3 -1 needles)
    input_config(${WORK}/${name}.json "${data}" ${extractor})
    inklearn(r run ${WORK}/${name}.json --out ${WORK}/out-${name} -q)
    expect_fail(r ${needles})
    expect_no_results(${WORK}/out-${name})
  endforeach()
  # A one-pixel stroke that is not left out (min_stroke_samples 1) has no time span: an error.
  file(WRITE ${WORK}/dot.json "{\"schema_version\": 1, \"pipeline\": \"character\", \"data\": {\"image\": \"img/one_pixel.png\"},
    \"stroke_extractor\": {\"plugin\": \"skeleton\"}, \"character\": {\"min_stroke_samples\": 1}, \"outputs\": {\"figures\": false}}")
  inklearn(r run ${WORK}/dot.json --out ${WORK}/out-dot -q)
  expect_fail(r "stroke 1")
  expect_no_results(${WORK}/out-dot)

elseif(CASE STREQUAL "character_stroke_measures")  # order, direction, distance, ground truth (docs/formats.md)
  # metrics.json "strokes" of one run: reference, count, order and direction shares.
  function(expect_strokes dir reference order direction)
    expect_valid(${dir}/metrics.json character-metrics)
    expect_valid(${dir}/summary.json character-summary)
    json_get(ref ${dir}/metrics.json strokes reference)
    json_get(count ${dir}/metrics.json strokes count_right)
    json_get(o ${dir}/metrics.json strokes order_right)
    json_get(d ${dir}/metrics.json strokes direction_right)
    if(NOT ref STREQUAL "${reference}" OR NOT count STREQUAL "ON" OR NOT o EQUAL ${order} OR NOT d EQUAL ${direction})
      message(FATAL_ERROR "${dir}: reference '${ref}', count right ${count}, order ${o}, direction ${d}; "
                          "expected '${reference}', ON, ${order}, ${direction}")
    endif()
    expect_number(${dir}/summary.json EQUAL ${direction} metrics stroke_direction_right)
    expect_number(${dir}/metrics.json GREATER 0 strokes turning learnt)
    expect_number(${dir}/metrics.json GREATER 0 strokes turning median)
    expect_number(${dir}/metrics.json LESS 4 strokes median_dtw_px)
  endfunction()
  execute_process(COMMAND ${CHECK} truth ${HANZI}/6c34.json 256 ${WORK}/truth RESULT_VARIABLE rc)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "inklearn_character_check truth failed")
  endif()
  # 水 rendered from its prior, with the ground truth of that render: every ink sample on its
  # stroke, the learnt trajectories on the true medians.
  set(gt "\"ground_truth\": {\"labels\": \"truth/labels.png\", \"medians\": \"truth/medians.json\"}")
  input_config(${WORK}/truth.json "{\"stroke_data\": \"${HANZI}/6c34.json\", ${gt}}" hanzi-strokes)
  inklearn(r run ${WORK}/truth.json --out ${WORK}/out-truth -q)
  expect_ok(r)
  expect_strokes(${WORK}/out-truth "true medians" 1 1)
  expect_number(${WORK}/out-truth/summary.json GREATER 0.95 metrics ink_on_right_stroke)
  expect_number(${WORK}/out-truth/metrics.json GREATER 0.95 strokes ground_truth ink_covered)
  expect_number(${WORK}/out-truth/summary.json LESS 3 metrics true_median_dtw_px)
  # The same run judged against true medians whose first stroke runs the other way: caught.
  string(REPLACE "medians.json" "reversed1.json" gt_reversed "${gt}")
  input_config(${WORK}/reversed.json "{\"stroke_data\": \"${HANZI}/6c34.json\", ${gt_reversed}}" hanzi-strokes)
  inklearn(r run ${WORK}/reversed.json --out ${WORK}/out-reversed -q)
  expect_ok(r)
  expect_strokes(${WORK}/out-reversed "true medians" 1 0.75)
  json_get(first ${WORK}/out-reversed/metrics.json strokes strokes 0 direction_right)
  if(NOT first STREQUAL "OFF")
    message(FATAL_ERROR "a stroke written against its true median: direction_right ${first}")
  endif()
  expect_number(${WORK}/out-reversed/metrics.json GREATER 20 strokes strokes 0 reference_dtw_px)
  # hanzi_dir + character + a separate image: UKai's 水 with the folder's document as the prior.
  # The skeleton takes order and direction from it; with the prior ignored its rules swap the
  # 横撇 and the short 撇 (docs/stroke-extraction.md), and the order share shows it.
  set(ukai "\"hanzi_dir\": \"${HANZI}\", \"character\": \"水\", \"image\": \"${HANZI}/ukai_6c34.png\"")
  input_config(${WORK}/ukai.json "{${ukai}}" skeleton)
  inklearn(r run ${WORK}/ukai.json --out ${WORK}/out-ukai -q)
  expect_ok(r)
  json_get(image ${WORK}/out-ukai/summary.json input image)
  if(NOT image MATCHES "ukai_6c34.png$")
    message(FATAL_ERROR "hanzi_dir + image learnt from '${image}'")
  endif()
  expect_strokes(${WORK}/out-ukai "prior, box-aligned to the ink" 1 1)
  file(READ ${WORK}/ukai.json doc)
  string(JSON doc SET "${doc}" stroke_extractor params "{\"prior\": \"ignore\"}")
  file(WRITE ${WORK}/ukai-rules.json "${doc}")
  inklearn(r run ${WORK}/ukai-rules.json --out ${WORK}/out-ukai-rules -q)
  expect_ok(r)
  expect_strokes(${WORK}/out-ukai-rules "prior, box-aligned to the ink" 0.5 1)
  # Without stroke data there is nothing to compare with: null, with the reason.
  input_config(${WORK}/plain.json "{\"image\": \"${HANZI}/ukai_6c34.png\"}" skeleton)
  inklearn(r run ${WORK}/plain.json --out ${WORK}/out-plain -q)
  expect_ok(r)
  json_get(reason ${WORK}/out-plain/summary.json unavailable stroke_order_right)
  if(NOT reason MATCHES "no prior")
    message(FATAL_ERROR "no prior: stroke_order_right unavailable because '${reason}'")
  endif()
  # A label image of another size is refused before anything is written.
  execute_process(COMMAND ${CHECK} fixtures ${WORK}/img ${HANZI}/6c34.png)
  string(REPLACE "truth/labels.png" "img/ink_1x1.png" gt_bad "${gt}")
  input_config(${WORK}/bad.json "{\"stroke_data\": \"${HANZI}/6c34.json\", ${gt_bad}}" hanzi-strokes)
  inklearn(r run ${WORK}/bad.json --out ${WORK}/out-bad -q)
  expect_fail(r "the label image is 1x1")
  expect_no_results(${WORK}/out-bad)
  # A study naming an image folder: the run learns from the folder's image, the prior from data.
  file(MAKE_DIRECTORY ${WORK}/images)
  file(COPY_FILE ${HANZI}/ukai_6c34.png ${WORK}/images/6c34.png)
  file(WRITE ${WORK}/study.json "{\"schema_version\": 1, \"base\": \"ukai.json\", \"data\": \"${HANZI}\",
    \"images\": \"images\", \"items\": [\"水\"], \"variants\": [{\"name\": \"skeleton\", \"patch\": {}}],
    \"metrics\": [\"ssim\", \"stroke_order_right\", \"stroke_direction_right\", \"turning_ratio\"],
    \"figures\": {\"grid\": [], \"box_plots\": false}}")
  inklearn(r bench ${WORK}/study.json --out ${WORK}/study -q)
  expect_ok(r)
  file(READ ${WORK}/study/runs.jsonl rows)
  string(JSON order GET "${rows}" metrics stroke_order_right)
  if(NOT order EQUAL 1)
    message(FATAL_ERROR "study with an image folder: runs.jsonl ${rows}")
  endif()
  json_get(image ${WORK}/study/runs/6c34/skeleton/seed-1/summary.json input image)
  if(NOT image MATCHES "images/6c34.png$")
    message(FATAL_ERROR "the study's run learnt from '${image}'")
  endif()
  file(REMOVE ${WORK}/images/6c34.png)
  inklearn(r bench ${WORK}/study.json --out ${WORK}/study-missing -q)
  expect_fail(r "no image of 水")

elseif(CASE STREQUAL "character_validate")  # config errors name the JSON pointer
  file(READ ${SOURCE_DIR}/configs/default.json base)
  foreach(item "typo|character;generalise;scal|0.5|/character/generalise/scal: unknown key"
               "range|character;generalise;scale|0|/character/generalise/scale"
               "lasa_key|lasa|{}|/lasa"
               "metric|metrics|[\"psnx\"]|/metrics/0: unknown metric plugin 'psnx'"
               "metric_kind|metrics|[\"gmm\"]|/metrics/0: plugin 'gmm' is a mixture-model plugin"
               "slot_kind|renderer;plugin|\"dmp\"|/renderer/plugin: plugin 'dmp' is a movement-primitive plugin"
               "data|data|{\"hanzi_dir\": \"x\"}|/data")
    patched_case("${item}" "${base}" name doc needle)
    file(WRITE ${WORK}/bad-${name}.json "${doc}")
    if(name MATCHES "^metric")
      inklearn(r run ${WORK}/bad-${name}.json --out ${WORK}/out-${name} -q)
      expect_no_results(${WORK}/out-${name})
    else()
      inklearn(r validate ${WORK}/bad-${name}.json)
    endif()
    expect_fail(r "${needle}")
  endforeach()
  file(READ ${SOURCE_DIR}/configs/lasa-cshape.json lasa)
  string(JSON lasa SET "${lasa}" renderer "{\"plugin\": \"brush\"}")
  file(WRITE ${WORK}/lasa-renderer.json "${lasa}")
  inklearn(r validate ${WORK}/lasa-renderer.json)
  expect_fail(r "/renderer")

else()
  message(FATAL_ERROR "unknown character e2e case '${CASE}'")
endif()
