# Package "simd": header only. INKLEARN_SIMD_CLONES compiles a function for x86-64-v3 and for
# generic x86-64 and dispatches by CPU when its library loads (include/inklearn/simd/clones.hpp).
# Used by the iqa, gmm and dmp plugins and by curved-em. exp.hpp and log.hpp: e^x for x <= 0 and
# log x in plain arithmetic that vectorises (the E-steps of gmm and curved-em, curved-em's arc
# lengths, the dmp's activations).
add_library(inklearn_simd INTERFACE)
target_include_directories(inklearn_simd INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
if(INKLEARN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
