# Package "host": the `inklearn` command-line program and the pipelines it runs.
# inklearn_host_lib holds everything but main() so the unit tests can link it. OpenCV and matio
# are used only inside src/ (never in the public headers under include/inklearn/host/).
file(GLOB_RECURSE INKLEARN_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM INKLEARN_HOST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/main.cpp)
set(INKLEARN_HOST_GENERATED ${CMAKE_CURRENT_BINARY_DIR}/generated)

# ---- The JSON Schemas of schemas/ are embedded, so the binary works from any folder -----------
# Each schemas/<name>.schema.json becomes the entry "<name>"; a changed schema re-runs CMake.
file(GLOB INKLEARN_SCHEMA_FILES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/schemas/*.schema.json)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${INKLEARN_SCHEMA_FILES})
set(INKLEARN_SCHEMA_ENTRIES "")
foreach(schema_file ${INKLEARN_SCHEMA_FILES})
  get_filename_component(schema_name ${schema_file} NAME)
  string(REPLACE ".schema.json" "" schema_name ${schema_name})
  file(READ ${schema_file} schema_text)
  string(APPEND INKLEARN_SCHEMA_ENTRIES
    "    {\"${schema_name}\", R\"inklearn_schema(${schema_text})inklearn_schema\"},\n")
endforeach()
configure_file(src/config/embedded_schemas.cpp.in ${INKLEARN_HOST_GENERATED}/embedded_schemas.cpp @ONLY)

# ---- The report page's script and style (host/src/report/assets) are embedded the same way ----
# Each assets/<file> becomes the entry "<file>" (report.js, report.css, ...).
file(GLOB INKLEARN_REPORT_ASSETS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/report/assets/*)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${INKLEARN_REPORT_ASSETS})
set(INKLEARN_REPORT_ASSET_ENTRIES "")
foreach(asset_file ${INKLEARN_REPORT_ASSETS})
  get_filename_component(asset_name ${asset_file} NAME)
  file(READ ${asset_file} asset_text)
  string(APPEND INKLEARN_REPORT_ASSET_ENTRIES
    "    {\"${asset_name}\", R\"inklearn_asset(${asset_text})inklearn_asset\"},\n")
endforeach()
configure_file(src/report/embedded_assets.cpp.in ${INKLEARN_HOST_GENERATED}/embedded_report_assets.cpp @ONLY)

# ---- Git revision, refreshed on every build (only rewritten when it changes) ------------------
set(INKLEARN_GIT_SHA_CPP ${INKLEARN_HOST_GENERATED}/git_sha.cpp)
set(INKLEARN_GIT_SHA_ARGS -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DOUT=${INKLEARN_GIT_SHA_CPP}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/cmake/git_sha.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${INKLEARN_GIT_SHA_ARGS})
add_custom_target(inklearn_host_git_sha COMMAND ${CMAKE_COMMAND} ${INKLEARN_GIT_SHA_ARGS}
  BYPRODUCTS ${INKLEARN_GIT_SHA_CPP} COMMENT "inklearn: git revision" VERBATIM)

add_library(inklearn_host_lib STATIC ${INKLEARN_HOST_SOURCES}
  ${INKLEARN_HOST_GENERATED}/embedded_schemas.cpp ${INKLEARN_HOST_GENERATED}/embedded_report_assets.cpp
  ${INKLEARN_GIT_SHA_CPP})
add_dependencies(inklearn_host_lib inklearn_host_git_sha)
target_include_directories(inklearn_host_lib
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${MATIO_INCLUDE_DIR})
target_compile_definitions(inklearn_host_lib PRIVATE INKLEARN_HOST_VERSION="${PROJECT_VERSION}")
target_link_libraries(inklearn_host_lib
  PUBLIC inklearn_core CLI11::CLI11
  PUBLIC inklearn_glyph inklearn_time_encoding inklearn_deviation inklearn_registration inklearn_stroke_measures
  PRIVATE opencv_core opencv_imgproc ${MATIO_LIBRARY} ZLIB::ZLIB ${CMAKE_DL_LIBS})
# The image codecs are a library of their own, opened at the first image read or written
# (src/io/codecs.hpp); whatever links the host library gets it built.
add_subdirectory(codecs)
add_dependencies(inklearn_host_lib inklearn_codecs)

add_executable(inklearn src/cli/main.cpp)
target_link_libraries(inklearn PRIVATE inklearn_host_lib)
install(TARGETS inklearn RUNTIME DESTINATION bin)

if(INKLEARN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
