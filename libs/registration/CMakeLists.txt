# Package "registration": registers a character's prior (hanzi-writer-data outlines and medians) to
# an ink image by coherent point drift and labels every ink pixel with its stroke; also the
# synthetic test sets ("another hand" deformations with ground truth, font renderings).
# Public headers use only Eigen, core and glyph types; OpenCV (FreeType) stays in src/.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc freetype)
inklearn_add_library(inklearn_registration
  LIBS inklearn_glyph Eigen3::Eigen
  PRIVATE_LIBS inklearn_thinning opencv_core opencv_imgproc opencv_freetype)
# -fopenmp-simd: the E-step's `#pragma omp simd` loops vectorise (no OpenMP runtime);
# -fno-math-errno lets nearbyint vectorise.
target_compile_options(inklearn_registration PRIVATE -fopenmp-simd -fno-math-errno)
