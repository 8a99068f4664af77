# The reference is OpenCV ximgproc's thinning itself: only this test links it.
find_package(OpenCV 4.6 REQUIRED COMPONENTS core imgproc ximgproc)
inklearn_add_test(thinning_tests SOURCES thinning_test.cpp LIBS inklearn_thinning opencv_core opencv_imgproc opencv_ximgproc)
