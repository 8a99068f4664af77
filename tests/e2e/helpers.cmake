# Helpers shared by the end-to-end drivers (driver.cmake, character_driver.cmake): run the
# program, expect success or a clear failure, check files, schemas and metric bounds.
# The including script defines INKLEARN (the program) and, for expect_png, PNG_CHECK.

# scaled_seconds(<var> <seconds>): seconds times $INKLEARN_TEST_TIME_SCALE (scripts/sanitize.sh
# sets it for the slower instrumented builds; 1 otherwise).
function(scaled_seconds var seconds)
  set(scale 1)
  if(DEFINED ENV{INKLEARN_TEST_TIME_SCALE})
    set(scale $ENV{INKLEARN_TEST_TIME_SCALE})
  endif()
  math(EXPR scaled "${seconds} * ${scale}")
  set(${var} ${scaled} PARENT_SCOPE)
endfunction()

# inklearn(<prefix> args...): runs the program; sets <prefix>_rc, <prefix>_out, <prefix>_err.
# The command's time limit is 100 s, scaled.
function(inklearn prefix)
  scaled_seconds(limit 100)
  execute_process(COMMAND ${INKLEARN} ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT ${limit})
  set(${prefix}_rc "${rc}" PARENT_SCOPE)
  set(${prefix}_out "${out}" PARENT_SCOPE)
  set(${prefix}_err "${err}" PARENT_SCOPE)
endfunction()

function(expect_ok prefix)
  if(NOT "${${prefix}_rc}" STREQUAL "0")
    message(FATAL_ERROR "${prefix}: expected success, got exit '${${prefix}_rc}'\nstdout: ${${prefix}_out}\nstderr: ${${prefix}_err}")
  endif()
endfunction()

# expect_fail(<prefix> <needle>...): non-zero exit, one error paragraph containing every needle.
function(expect_fail prefix)
  if("${${prefix}_rc}" STREQUAL "0")
    message(FATAL_ERROR "${prefix}: expected a failure, got exit 0\nstdout: ${${prefix}_out}")
  endif()
  string(FIND "${${prefix}_err}" "inklearn: error: " at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${prefix}: stderr has no 'inklearn: error:' paragraph: ${${prefix}_err}")
  endif()
  expect_contains("${${prefix}_err}" ${ARGN})
endfunction()

# expect_contains(<text> needle...): FATAL unless every needle occurs in <text>.
function(expect_contains text)
  foreach(needle ${ARGN})
    string(FIND "${text}" "${needle}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "expected '${needle}' in:\n${text}")
    endif()
  endforeach()
endfunction()

function(expect_files dir)
  foreach(f ${ARGN})
    if(NOT EXISTS ${dir}/${f})
      message(FATAL_ERROR "missing output ${dir}/${f}")
    endif()
  endforeach()
endfunction()

# expect_no_results(<dir>): neither the folder nor a temporary <dir>.tmp-* beside it exists.
function(expect_no_results dir)
  file(GLOB leftovers ${dir} ${dir}.tmp-*)
  if(leftovers)
    message(FATAL_ERROR "a failed run left results behind: ${leftovers}")
  endif()
endfunction()

# expect_png(<file> <width> <height> <min colours>): a decodable image of that size that is not
# blank (inklearn_png_check: at least <min colours> colours on 50 pixels or more each).
function(expect_png file width height min_colours)
  execute_process(COMMAND ${PNG_CHECK} ${file} ${width} ${height} ${min_colours}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  message(STATUS "${out}")
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "${file}: not the expected figure:\n${out}${err}")
  endif()
endfunction()

function(expect_valid file schema)
  inklearn(v validate --schema ${schema} ${file})
  expect_ok(v)
endfunction()

# json_get(<var> <file> <path>...): the value at the path (numbers as text).
function(json_get var file)
  file(READ ${file} text)
  string(JSON value GET "${text}" ${ARGN})
  set(${var} "${value}" PARENT_SCOPE)
endfunction()

# expect_number(<file> <LESS|GREATER_EQUAL> <bound> <path>...)
function(expect_number file op bound)
  json_get(value ${file} ${ARGN})
  if(NOT value ${op} ${bound})
    string(REPLACE ";" "/" path "${ARGN}")
    message(FATAL_ERROR "${file}: ${path} = ${value}, expected ${op} ${bound}")
  endif()
  string(REPLACE ";" "/" path "${ARGN}")
  message(STATUS "${path} = ${value} (bound: ${op} ${bound})")
endfunction()

# patched_case(ITEM BASE NAME_VAR DOC_VAR NEEDLE_VAR): ITEM is "name|key;key;...|json value|expected
# message"; sets NAME_VAR, DOC_VAR (BASE with the value set at the key path) and NEEDLE_VAR.
function(patched_case item base name_var doc_var needle_var)
  string(REPLACE "|" ";" parts "${item}")
  list(GET parts 0 name)
  list(GET parts -1 needle)
  list(GET parts -2 value)
  list(SUBLIST parts 1 -1 path)
  list(REMOVE_AT path -1 -2)
  string(JSON doc SET "${base}" ${path} "${value}")
  set(${name_var} "${name}" PARENT_SCOPE)
  set(${doc_var} "${doc}" PARENT_SCOPE)
  set(${needle_var} "${needle}" PARENT_SCOPE)
endfunction()
