# Package "thinning": Zhang-Suen and Guo-Hall thinning of 8-bit ink masks to one-pixel skeletons,
# the same pixels as OpenCV ximgproc's thinning (tests/ check it) without linking ximgproc, which
# pulls some 120 shared libraries (video, calib3d, dnn, GDAL through imgcodecs) into every process
# that loads the skeleton plugin or the host. Pure C++ over core.
inklearn_add_library(inklearn_thinning)
