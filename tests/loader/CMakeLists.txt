# Loader tests: every way a plugin file can be wrong, each with a clear error.
set(fixture_root ${CMAKE_BINARY_DIR}/test-plugins)

# fixture(<target> <subdir> [definitions...]): the single-Gaussian fixture into test-plugins/<subdir>.
function(loader_fixture target subdir)
  inklearn_add_plugin(${target} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/single_gaussian.cpp)
  set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${fixture_root}/${subdir})
  target_compile_definitions(${target} PRIVATE ${ARGN})
  set_property(TARGET ${target} PROPERTY EXCLUDE_FROM_ALL ON)
  add_dependencies(loader_tests ${target})
endfunction()

inklearn_add_test(loader_tests SOURCES loader_test.cpp LIBS inklearn_core LABEL unit)
target_compile_definitions(loader_tests PRIVATE INKLEARN_FIXTURE_DIR="${fixture_root}")
target_include_directories(loader_tests PRIVATE ${PROJECT_SOURCE_DIR}/core/src)  # manifest_check.hpp

loader_fixture(fixture_good good)
loader_fixture(fixture_good_copy dup)
loader_fixture(fixture_dup dup [[FIXTURE_ID="single-gaussian"]])
set_target_properties(fixture_dup PROPERTIES OUTPUT_NAME fixture_zdup)
loader_fixture(fixture_abi abi FIXTURE_ABI=999)
loader_fixture(fixture_build build [[FIXTURE_BUILD_ID="gcc 0.0 (another toolchain)"]])

add_library(fixture_not_a_plugin MODULE fixtures/not_a_plugin.cpp)
set_target_properties(fixture_not_a_plugin PROPERTIES PREFIX "inklearn_plugin_" OUTPUT_NAME not_a_plugin
  LIBRARY_OUTPUT_DIRECTORY ${fixture_root}/notplugin EXCLUDE_FROM_ALL ON)
add_dependencies(loader_tests fixture_not_a_plugin)
file(MAKE_DIRECTORY ${fixture_root}/garbage)
file(WRITE ${fixture_root}/garbage/inklearn_plugin_garbage.so "this is not an ELF file\n")

# Every shipped plugin exports exactly one dynamic symbol: the manifest (version script).
add_test(NAME loader.plugins_export_only_the_manifest
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_exports.sh ${INKLEARN_PLUGIN_DIR})
set_tests_properties(loader.plugins_export_only_the_manifest PROPERTIES LABELS unit)

# A mixture that segfaults, aborts, hangs or exhausts memory in fit: the study runner's worker
# processes must record such runs as failed and go on (tests/e2e/study_driver.cmake, bench_crash).
inklearn_add_plugin(fixture_crashing_mixture SOURCES fixtures/crashing_mixture.cpp)
set_target_properties(fixture_crashing_mixture PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${fixture_root}/crash
  OUTPUT_NAME crashing_mixture)
# A library that crashes in its static constructor: rejected by the loader's child-process probe.
inklearn_add_plugin(fixture_crash SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/crash_on_load.cpp)
set_target_properties(fixture_crash PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${fixture_root}/crash-on-load EXCLUDE_FROM_ALL ON)
add_dependencies(loader_tests fixture_crash)
# One folder of four, probed in one child: a good library, one that crashes, one that exits, a
# good one; the probe must name the two and go on past each.
loader_fixture(fixture_mixed_first mixed [[FIXTURE_ID="first"]])
set_target_properties(fixture_mixed_first PROPERTIES OUTPUT_NAME a_first)
loader_fixture(fixture_mixed_last mixed [[FIXTURE_ID="last"]])
set_target_properties(fixture_mixed_last PROPERTIES OUTPUT_NAME z_last)
foreach(kind crash exit)
  inklearn_add_plugin(fixture_mixed_${kind} SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/fixtures/crash_on_load.cpp)
  set_target_properties(fixture_mixed_${kind} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${fixture_root}/mixed
    OUTPUT_NAME m_${kind} EXCLUDE_FROM_ALL ON)
  add_dependencies(loader_tests fixture_mixed_${kind})
endforeach()
target_compile_definitions(fixture_mixed_exit PRIVATE FIXTURE_EXIT)
