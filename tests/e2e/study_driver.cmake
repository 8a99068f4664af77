# End-to-end cases of `inklearn compare` and `inklearn bench` (docs/studies.md):
#   cmake -DCASE=<case> -DINKLEARN=<bin> -DFIXTURES=<bin> -DSOURCE_DIR=<src> -DWORK=<dir> -P study_driver.cmake
# FATAL_ERROR = failure; "E2E-SKIP: ..." = skipped. Each case takes a few seconds.
cmake_minimum_required(VERSION 3.25)
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})

include(${CMAKE_CURRENT_LIST_DIR}/helpers.cmake)

function(expect_contains text)
  foreach(needle ${ARGN})
    string(FIND "${text}" "${needle}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "expected '${needle}' in:\n${text}")
    endif()
  endforeach()
endfunction()

function(expect_same a b)
  file(READ ${a} ta)
  file(READ ${b} tb)
  if(NOT ta STREQUAL tb)
    message(FATAL_ERROR "${a} and ${b} differ:\n--- ${a}\n${ta}\n--- ${b}\n${tb}")
  endif()
endfunction()

function(line_count var file)
  file(STRINGS ${file} lines)
  list(LENGTH lines n)
  set(${var} ${n} PARENT_SCOPE)
endfunction()

# compare --json on one pair: valid document, the eight referenced metrics with a direction,
# LPIPS/DISTS (when their plugin is built) unavailable with the reason. The values themselves are
# checked against expected.json and against the plugins in host/tests/compare_test.cpp.
function(check_pair name)
  set(iqa ${SOURCE_DIR}/tests/data/iqa)
  inklearn(c compare ${iqa}/ref_water.png ${iqa}/dist_${name}.png --json)
  expect_ok(c)
  file(WRITE ${WORK}/compare_${name}.json "${c_out}")
  expect_valid(${WORK}/compare_${name}.json compare)
  string(JSON n LENGTH "${c_out}" metrics)
  math(EXPR last "${n} - 1")
  set(ids "")
  foreach(i RANGE ${last})
    string(JSON id GET "${c_out}" metrics ${i} id)
    string(JSON available GET "${c_out}" metrics ${i} available)
    string(JSON better GET "${c_out}" metrics ${i} better)
    string(JSON type TYPE "${c_out}" metrics ${i} value)
    list(APPEND ids ${id})
    if(id STREQUAL "lpips" OR id STREQUAL "dists")
      string(JSON reason GET "${c_out}" metrics ${i} reason)
      if(available OR NOT reason MATCHES "no ONNX model" OR NOT type STREQUAL "NULL")
        message(FATAL_ERROR "${id} without a model must be unavailable with its reason, got ${available} ${type} '${reason}'")
      endif()
    elseif(NOT available OR NOT type STREQUAL "NUMBER")
      message(FATAL_ERROR "compare ${name}: ${id} is unavailable:\n${c_out}")
    endif()
    if(NOT better MATCHES "^(higher|lower)$")
      message(FATAL_ERROR "${id}: better = '${better}'")
    endif()
  endforeach()
  foreach(want psnr fsim ssim vsi vif ifc voi mse)
    if(NOT want IN_LIST ids)
      message(FATAL_ERROR "compare ${name}: no ${want} in ${ids}")
    endif()
  endforeach()
endfunction()

# The tiny study: 2 synthetic LASA shapes x 2 variants (4 and 3 mixture components), one seed.
function(write_tiny_study file)
  file(WRITE ${file} [=[{
  "schema_version": 1, "name": "tiny",
  "base": {"schema_version": 1, "pipeline": "lasa",
           "mixture": {"plugin": "gmm", "params": {"components": 4}}, "regressor": {"plugin": "gmr"},
           "primitive": {"plugin": "dmp"}, "lasa": {"steps": 200}},
  "data": "data",
  "items": ["Synthetic", "Synthetic2"],
  "variants": [{"name": "K4", "description": "4 components"},
               {"name": "K3", "base": "K4", "patch": {"mixture": {"params": {"components": 3}}}}],
  "metrics": ["gmr_rmse_to_demo_mean", "tube_3sigma_fraction", "dmp_rmse_to_gmr"],
  "ordering": ["K3", "K4"]
}
]=])
endfunction()

# ---- cases ----------------------------------------------------------------------------------
if(CASE STREQUAL "compare_pairs")
  foreach(pair blur shift3 thick noise)
    check_pair(${pair})
  endforeach()
  set(iqa ${SOURCE_DIR}/tests/data/iqa)
  inklearn(t compare ${iqa}/ref_water.png ${iqa}/dist_blur.png)
  expect_ok(t)
  expect_contains("${t_out}" "PSNR" "higher is better" "MSE" "lower is better" "ideal +inf")
  inklearn(s compare ${iqa}/ref_water.png ${iqa}/dist_blur.png --metrics psnr,voi --json)
  expect_ok(s)
  string(JSON n LENGTH "${s_out}" metrics)
  string(JSON second GET "${s_out}" metrics 1 id)
  if(NOT n EQUAL 2 OR NOT second STREQUAL "voi")
    message(FATAL_ERROR "--metrics psnr,voi gave ${n} metrics, second '${second}'")
  endif()

elseif(CASE STREQUAL "compare_inputs")  # conversions with a note, refusals with a clear error
  set(iqa ${SOURCE_DIR}/tests/data/iqa)
  set(data ${SOURCE_DIR}/tests/e2e/data/compare)
  foreach(item "water_rgb|colour converted to gray" "water_rgba|alpha channel composited" "water_gray_alpha|alpha channel composited"
               "water_gray16|16-bit samples converted")
    string(REPLACE "|" ";" item "${item}")
    list(GET item 0 file)
    list(GET item 1 note)
    inklearn(c compare ${iqa}/ref_water.png ${data}/${file}.png --metrics psnr,mse --json)
    expect_ok(c)
    expect_contains("${c_err}" "inklearn: note: " "${note}")
    string(JSON psnr GET "${c_out}" metrics 0 value)
    string(JSON mse GET "${c_out}" metrics 1 value)
    if(NOT psnr STREQUAL "inf" OR NOT mse EQUAL 0)
      message(FATAL_ERROR "${file}: converted back to the original, expected PSNR inf and MSE 0, got ${psnr} ${mse}")
    endif()
  endforeach()
  inklearn(r compare ${iqa}/ref_water.png ${data}/truncated.png)
  expect_fail(r "truncated.png" "not a readable image")
  inklearn(r compare ${iqa}/ref_water.png ${data}/water_crop128.png)
  expect_fail(r "image sizes differ" "256x256" "128x128")
  inklearn(r compare ${iqa}/ref_water.png ${WORK}/missing.png)
  expect_fail(r "missing.png: no such image file")
  inklearn(r compare ${iqa}/ref_water.png ${iqa}/dist_blur.png --metrics psnr,rmse)
  expect_fail(r "--metrics: 'rmse' is not a metric plugin" "psnr")
  inklearn(r compare ${iqa}/ref_water.png ${iqa}/ref_water.png --json)
  expect_ok(r)
  string(JSON ssim GET "${r_out}" metrics 2 value)
  string(JSON ssim_id GET "${r_out}" metrics 2 id)
  if(NOT ssim_id STREQUAL "ssim" OR NOT ssim EQUAL 1)
    message(FATAL_ERROR "identical images: ${ssim_id} = ${ssim}, expected ssim = 1")
  endif()

elseif(CASE STREQUAL "bench_resume")  # interrupted + resumed = the same summary as one straight run
  execute_process(COMMAND ${FIXTURES} ${WORK}/data RESULT_VARIABLE rc)
  write_tiny_study(${WORK}/tiny.json)
  inklearn(v validate ${WORK}/tiny.json)
  expect_ok(v)
  expect_contains("${v_out}" "valid study of the lasa pipeline; 2 items x 2 variants x 1 seeds = 4 runs")
  inklearn(a bench ${WORK}/tiny.json --out ${WORK}/straight --jobs 2)
  expect_ok(a)
  expect_contains("${a_err}" "[bench] 4/4")
  expect_files(${WORK}/straight runs.jsonl summary.md summary.csv timings.csv study.resolved.json figures/grid.png
               figures/box_gmr_rmse_to_demo_mean.png runs/Synthetic/K3/seed-1/Synthetic/metrics.json
               runs/Synthetic2/K4/seed-1/config.resolved.json)
  expect_valid(${WORK}/straight/study.resolved.json study-resolved)
  line_count(n ${WORK}/straight/runs.jsonl)
  if(NOT n EQUAL 4)
    message(FATAL_ERROR "runs.jsonl has ${n} lines, expected 4")
  endif()
  file(STRINGS ${WORK}/straight/runs.jsonl rows)
  list(GET rows 0 first)
  file(WRITE ${WORK}/row.json "${first}")
  expect_valid(${WORK}/row.json study-run)
  file(READ ${WORK}/straight/summary.md md)
  expect_contains("${md}" "# Study tiny" "runs: 4 ok, 0 failed" "## Claimed ordering: K4 ≥ K3" "Wilcoxon" "### gmr_rmse_to_demo_mean")

  # Stopped after one run: no summary yet; then a kill in the middle of writing a line.
  inklearn(b bench ${WORK}/tiny.json --out ${WORK}/resumed --jobs 2 --stop-after 1 -q)
  expect_ok(b)
  expect_contains("${b_out}" "stopped before the end" "--resume")
  if(EXISTS ${WORK}/resumed/summary.md)
    message(FATAL_ERROR "a stopped study wrote its summary")
  endif()
  file(APPEND ${WORK}/resumed/runs.jsonl "{\"item\": \"Synthetic2\", \"variant\": \"K")
  file(MAKE_DIRECTORY ${WORK}/resumed/runs/Synthetic2/K4/seed-1.tmp-killed)  # a run killed half-way
  inklearn(again bench ${WORK}/tiny.json --out ${WORK}/resumed)
  expect_fail(again "already exists" "--resume")
  inklearn(c bench ${WORK}/tiny.json --out ${WORK}/resumed --jobs 1 --resume)  # one job: the same as two
  expect_ok(c)
  expect_contains("${c_err}" "dropped a partly written last line")
  expect_contains("${c_out}" "runs: 3 run now (0 failed), 1 already done, of 4")
  line_count(n ${WORK}/resumed/runs.jsonl)
  if(NOT n EQUAL 4)
    message(FATAL_ERROR "resumed runs.jsonl has ${n} lines, expected 4")
  endif()
  expect_same(${WORK}/straight/summary.md ${WORK}/resumed/summary.md)
  expect_same(${WORK}/straight/summary.csv ${WORK}/resumed/summary.csv)
  if(EXISTS ${WORK}/resumed/runs/Synthetic2/K4/seed-1.tmp-killed)
    message(FATAL_ERROR "the resumed run left the killed run's temporary folder behind")
  endif()
  # Resuming a finished study runs nothing and gives the same summary again.
  inklearn(d bench ${WORK}/tiny.json --out ${WORK}/resumed --resume -q)
  expect_ok(d)
  expect_contains("${d_out}" "runs: 0 run now (0 failed), 4 already done, of 4")
  expect_same(${WORK}/straight/summary.md ${WORK}/resumed/summary.md)
  # A changed study is not resumed into the old folder.
  file(READ ${WORK}/tiny.json text)
  string(JSON text SET "${text}" seeds "[1, 2]")
  file(WRITE ${WORK}/tiny2.json "${text}")
  inklearn(e bench ${WORK}/tiny2.json --out ${WORK}/resumed --resume)
  expect_fail(e "the study changed")

elseif(CASE STREQUAL "bench_failure")  # a failing item is a failed row, never fatal
  execute_process(COMMAND ${FIXTURES} ${WORK}/data RESULT_VARIABLE rc)
  write_tiny_study(${WORK}/tiny.json)
  file(READ ${WORK}/tiny.json text)
  string(JSON text SET "${text}" items "[\"Synthetic\", \"NanDemo\"]")
  file(WRITE ${WORK}/failing.json "${text}")
  inklearn(r bench ${WORK}/failing.json --out ${WORK}/out --jobs 2)
  expect_ok(r)
  expect_contains("${r_out}" "runs: 4 run now (2 failed)")
  expect_contains("${r_err}" "NanDemo K4 seed 1: failed" "not finite")
  file(READ ${WORK}/out/summary.md md)
  expect_contains("${md}" "runs: 2 ok, 2 failed" "## Failed runs" "| NanDemo | K3 | 1 |")
  file(STRINGS ${WORK}/out/runs.jsonl rows REGEX "NanDemo")
  list(GET rows 0 failed)
  file(WRITE ${WORK}/row.json "${failed}")
  expect_valid(${WORK}/row.json study-run)

elseif(CASE STREQUAL "bench_bad_configs")  # rejected with the JSON pointer, before any work
  execute_process(COMMAND ${FIXTURES} ${WORK}/data RESULT_VARIABLE rc)
  file(MAKE_DIRECTORY ${WORK}/empty)
  write_tiny_study(${WORK}/tiny.json)
  file(READ ${WORK}/tiny.json base)
  foreach(item "base|variants;1;base|\"K5\"|/variants/1/base: unknown variant 'K5'"
               "metric|metrics;0|\"rmsx\"|/metrics/0: unknown metric 'rmsx'"
               "plugin_metric|metrics;0|\"psnr\"|/metrics/0: metric plugin 'psnr' compares images"
               "no_items|items|[]|/items"
               "unknown_item|items|[\"Nope\"]|/items/0: unknown item 'Nope'"
               "empty_data|data|\"empty\"|/data: "
               "plugin|variants;1;patch;mixture;plugin|\"gmx\"|/variants/1 (K3) on item Synthetic: /mixture/plugin: unknown plugin 'gmx'"
               "param|variants;1;patch;mixture;params;tolx|1|/mixture/params/tolx: unknown parameter"
               "duplicate|variants;1;name|\"K4\"|/variants/1/name: duplicate variant name 'K4'"
               "typo|variants;0;patchh|{}|patchh"
               "ordering|ordering;1|\"K9\"|/ordering/1: unknown variant 'K9'")
    patched_case("${item}" "${base}" name doc needle)
    if(name STREQUAL "empty_data")
      string(JSON doc SET "${doc}" items "\"all\"")
    endif()
    file(WRITE ${WORK}/bad-${name}.json "${doc}")
    inklearn(r bench ${WORK}/bad-${name}.json --out ${WORK}/out-${name})
    expect_fail(r "bad-${name}.json" "${needle}")
    if(EXISTS ${WORK}/out-${name})
      message(FATAL_ERROR "${name}: a rejected study created its folder")
    endif()
  endforeach()
  inklearn(r bench ${WORK}/tiny.json --out ${WORK}/out-data --data ${WORK}/empty)
  expect_fail(r "--data: " "no LASA .mat files")
  inklearn(r bench ${WORK}/tiny.json --out ${WORK}/out-jobs --jobs 0)
  expect_fail(r "--jobs")

elseif(CASE STREQUAL "bench_table2")  # the paper's Table II on 水: ten metrics, the claim, Fig. 5
  inklearn(r bench ${SOURCE_DIR}/configs/table2.json --out ${WORK}/table2 --jobs 2)
  expect_ok(r)
  expect_files(${WORK}/table2 summary.md summary.csv figures/panel.png figures/grid.png)
  file(READ ${WORK}/table2/summary.md md)
  expect_contains("${md}" "runs: 3 ok, 0 failed" "## Beside the paper's Table II" "## Claimed ordering: FGMM+DA ≥ GMM+DA ≥ GMM"
                  "| GMM here | GMM published | GMM+DA here | GMM+DA published | FGMM+DA here | FGMM+DA published |"
                  "| PSNR↑ |" "| FSIM↑ |" "| SSIM↑ |" "| VSI↑ |" "| VIF↑ |" "| IFC↑ |" "| VOI↓ |" "| MSE↓ |"
                  "| DISTS↓ | unavailable | 0.3535 |" "| LPIPS↓ | unavailable | 0.3354 |" "| PSNR↑ | 1 |"
                  "| lpips | 3 | no ONNX model configured")
  # GMM+DA differs from GMM only after the fit: it reuses GMM's stroke fits (docs/studies.md,
  # "Shared fits") and still writes what a run of its own config writes.
  set(runs ${WORK}/table2/runs/6c34)
  expect_number(${runs}/GMM/seed-1/summary.json EQUAL 0 reused_fits)
  expect_number(${runs}/GMM+DA/seed-1/summary.json GREATER 0 reused_fits)
  expect_number(${runs}/FGMM+DA/seed-1/summary.json EQUAL 0 reused_fits)
  inklearn(r run ${SOURCE_DIR}/configs/water-gmm-da.json --out ${WORK}/gmm-da)
  expect_ok(r)
  foreach(f simulated.png strokes/01/learnt.csv strokes/04/learnt.csv)
    file(SHA256 ${runs}/GMM+DA/seed-1/${f} shared)
    file(SHA256 ${WORK}/gmm-da/${f} alone)
    if(NOT shared STREQUAL alone)
      message(FATAL_ERROR "GMM+DA in the study and configs/water-gmm-da.json alone differ in ${f}")
    endif()
  endforeach()

else()
  message(FATAL_ERROR "unknown e2e case '${CASE}'")
endif()
