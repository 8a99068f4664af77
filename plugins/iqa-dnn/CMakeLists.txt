# Plugin library "iqa-dnn": LPIPS and DISTS from user-supplied ONNX models (OpenCV dnn).
# tests/tiny_distance.onnx is a stand-in model written by tests/make_tiny_distance_model.py.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core dnn)
inklearn_add_plugin(iqa-dnn SOURCES src/onnx_metrics.cpp LIBS opencv_core opencv_dnn)

if(INKLEARN_BUILD_TESTS)
  inklearn_add_test(iqa_dnn_tests SOURCES tests/iqa_dnn_tests.cpp
    LIBS inklearn_core opencv_core opencv_imgproc opencv_imgcodecs)
  add_dependencies(iqa_dnn_tests iqa-dnn)
endif()
