# Plugin library "iqa": PSNR, MSE, SSIM, FSIM, VSI, VIF, IFC and VOI (docs/metrics.md), each
# checked against tests/data/iqa/expected.json. OpenCV (core, imgproc) is used inside only.
inklearn_add_plugin(iqa
  SOURCES src/plugins.cpp src/image_ops.cpp src/fft.cpp src/pixel_metrics.cpp src/ssim.cpp
          src/fsim.cpp src/vsi.cpp src/steerable_pyramid.cpp src/information_fidelity.cpp
  LIBS opencv_core opencv_imgproc inklearn_simd)
# sqrt without errno lets the per-pixel loops vectorise; results are unchanged. -fopenmp-simd
# honours `#pragma omp simd reduction` (sums vectorised in lanes; no OpenMP runtime).
target_compile_options(iqa PRIVATE -fno-math-errno -fopenmp-simd)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(iqa_tests SOURCES tests/iqa_tests.cpp LIBS inklearn_core opencv_core opencv_imgproc opencv_imgcodecs)
  add_dependencies(iqa_tests iqa)
endif()
