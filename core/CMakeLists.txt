# Package "core": interfaces, value types, parameters, config validation and the plugin loader.
# Public headers use only Eigen and nlohmann-json; Boost.DLL and valijson stay in src/.
file(GLOB INKLEARN_CORE_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(inklearn_core SHARED ${INKLEARN_CORE_SOURCES})
add_library(inklearn::core ALIAS inklearn_core)
include(GenerateExportHeader)
generate_export_header(inklearn_core BASE_NAME inklearn_core
  EXPORT_FILE_NAME ${CMAKE_CURRENT_BINARY_DIR}/include/inklearn/core/export.hpp)
target_include_directories(inklearn_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:include>)
target_compile_features(inklearn_core PUBLIC cxx_std_20)
target_include_directories(inklearn_core PRIVATE ${VALIJSON_INCLUDE_DIR})
target_link_libraries(inklearn_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE Boost::headers Boost::filesystem ${CMAKE_DL_LIBS})
set_target_properties(inklearn_core PROPERTIES OUTPUT_NAME inklearn_core
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR} EXPORT_NAME core)

# ---- Export: find_package(inklearn) gives inklearn::core and inklearn_add_plugin() -------------
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
install(TARGETS inklearn_core EXPORT inklearnTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} INCLUDES DESTINATION include)
install(DIRECTORY include/ ${CMAKE_CURRENT_BINARY_DIR}/include/ DESTINATION include)
install(EXPORT inklearnTargets NAMESPACE inklearn:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/inklearn)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/inklearnConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/inklearnConfig.cmake INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/inklearn)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/inklearnConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/inklearnConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/inklearnConfigVersion.cmake
  ${PROJECT_SOURCE_DIR}/cmake/InklearnPlugin.cmake ${PROJECT_SOURCE_DIR}/cmake/plugin.map
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/inklearn)
# The build tree is usable as a package too (inklearn_DIR=<build>/core): used by the external-plugin test.
export(EXPORT inklearnTargets NAMESPACE inklearn:: FILE ${CMAKE_CURRENT_BINARY_DIR}/inklearnTargets.cmake)
file(COPY ${PROJECT_SOURCE_DIR}/cmake/InklearnPlugin.cmake ${PROJECT_SOURCE_DIR}/cmake/plugin.map
  DESTINATION ${CMAKE_CURRENT_BINARY_DIR})

if(INKLEARN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
