# Fuzz targets (docs/reliability.md): one per parser of user files. Each fuzz_<t>.cpp defines
# LLVMFuzzerTestOneInput. In every build, replay_<t> runs it on the committed seed corpus
# (corpus/<t>/) and on each input that once crashed it (regressions/<t>/), as CTest cases. The
# libFuzzer executables fuzz_<t> exist only in the clang configuration of bench/fuzz/run.sh
# (INKLEARN_FUZZ=ON).
option(INKLEARN_FUZZ "Build the libFuzzer targets (clang only; see bench/fuzz/run.sh)" OFF)

# Each target compiles only the sources of its parser (not the whole host library), so the
# instrumented clang build stays small.
set(host ${PROJECT_SOURCE_DIR}/host/src)
set(fuzz_sources_config ${host}/config/config.cpp ${host}/config/schemas.cpp ${host}/study/merge_patch.cpp
    ${CMAKE_BINARY_DIR}/host/generated/embedded_schemas.cpp)
set(fuzz_sources_csv ${host}/io/csv.cpp)
set(fuzz_sources_lasa ${host}/io/lasa_data.cpp ${host}/io/mat5_layout.cpp)
set(fuzz_sources_image ${host}/io/image.cpp ${host}/io/codecs.cpp ${host}/pipelines/character/image.cpp)
set(fuzz_libs_config inklearn_core)
set(fuzz_libs_hanzi inklearn_glyph)
set(fuzz_libs_csv inklearn_core)
set(fuzz_libs_lasa inklearn_core ${MATIO_LIBRARY} ZLIB::ZLIB)
set(fuzz_libs_image inklearn_glyph inklearn_deviation inklearn_time_encoding opencv_core opencv_imgproc ${CMAKE_DL_LIBS})
set(fuzz_libs_manifest inklearn_core)

foreach(t config hanzi csv lasa image manifest)
  set(programs replay_${t})
  if(INKLEARN_FUZZ)
    list(APPEND programs fuzz_${t})
  endif()
  foreach(program ${programs})
    if(program MATCHES "^replay_")
      add_executable(${program} replay_main.cpp fuzz_${t}.cpp ${fuzz_sources_${t}})
    else()
      add_executable(${program} fuzz_${t}.cpp ${fuzz_sources_${t}})
      target_compile_options(${program} PRIVATE -fsanitize=fuzzer)
      target_link_options(${program} PRIVATE -fsanitize=fuzzer)
    endif()
    target_link_libraries(${program} PRIVATE ${fuzz_libs_${t}})
    target_include_directories(${program} PRIVATE ${PROJECT_SOURCE_DIR}/host/include ${host} ${MATIO_INCLUDE_DIR}
      ${PROJECT_SOURCE_DIR}/core/src)
    target_compile_definitions(${program} PRIVATE INKLEARN_HOST_VERSION="${PROJECT_VERSION}")
    if(t STREQUAL "image")
      add_dependencies(${program} inklearn_codecs)  # opened at run time (host/src/io/codecs.hpp)
    endif()
  endforeach()
  file(GLOB corpus CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${t}/*)
  add_test(NAME fuzz.${t}.corpus COMMAND replay_${t} ${corpus})
  set_tests_properties(fuzz.${t}.corpus PROPERTIES LABELS fuzz)
  inklearn_test_timeout(300 fuzz.${t}.corpus)
  file(GLOB crashes CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${t}/*)
  foreach(crash ${crashes})
    get_filename_component(crash_name ${crash} NAME)
    add_test(NAME fuzz.${t}.regression.${crash_name} COMMAND replay_${t} ${crash})
    set_tests_properties(fuzz.${t}.regression.${crash_name} PROPERTIES LABELS fuzz)
    inklearn_test_timeout(120 fuzz.${t}.regression.${crash_name})
  endforeach()
endforeach()

if(INKLEARN_FUZZ)
  # clang refuses GNU __attribute__ before a standard [[attribute]] (core/plugin.hpp writes
  # `INKLEARN_CORE_EXPORT [[noreturn]]`); the standard spelling of the same visibility is accepted.
  target_compile_definitions(inklearn_core PUBLIC "INKLEARN_CORE_EXPORT=[[gnu::visibility(\"default\")]]")
endif()
