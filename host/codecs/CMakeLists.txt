# libinklearn_codecs.so: OpenCV imgcodecs for the host, opened when an image is first read or
# written (host/src/io/codecs.hpp), so that the ≈ 120 shared libraries imgcodecs pulls in load only
# in processes that need them. Beside libinklearn_core.so in lib/, where the host's run path looks.
add_library(inklearn_codecs SHARED src/codecs.cpp)
target_include_directories(inklearn_codecs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_link_libraries(inklearn_codecs PRIVATE opencv_core opencv_imgcodecs)
install(TARGETS inklearn_codecs LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
