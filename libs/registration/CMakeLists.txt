# Package "registration": registers a character's prior (hanzi-writer-data outlines and medians) to
# an ink image by coherent point drift and labels every ink pixel with its stroke; also the
# synthetic test sets ("another hand" deformations with ground truth, font renderings).
# Public headers use only Eigen and core/glyph types; OpenCV (thinning, FreeType) stays in src/.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc ximgproc freetype)
file(GLOB INKLEARN_REGISTRATION_SOURCES CONFIGURE_DEPENDS src/*.cpp)
add_library(inklearn_registration STATIC ${INKLEARN_REGISTRATION_SOURCES})
add_library(inklearn::registration ALIAS inklearn_registration)
set_target_properties(inklearn_registration PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(inklearn_registration PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(inklearn_registration
  PUBLIC inklearn_core Eigen3::Eigen
  PRIVATE opencv_core opencv_imgproc opencv_ximgproc opencv_freetype)
# -fopenmp-simd: the E-step's `#pragma omp simd` reductions vectorise (no OpenMP runtime);
# -fno-math-errno lets nearbyint vectorise.
target_compile_options(inklearn_registration PRIVATE -fopenmp-simd -fno-math-errno)

if(INKLEARN_BUILD_TESTS)
  add_subdirectory(tests)
endif()
