# libinklearn_codecs.so: OpenCV imgcodecs for the host, opened when an image is first read or
# written (host/src/io/codecs.hpp), so that the ≈ 120 shared libraries imgcodecs pulls in load only
# in processes that need them. In lib/ beside libinklearn_core.so, where the host looks for it.
add_library(inklearn_codecs SHARED src/codecs.cpp)
target_include_directories(inklearn_codecs PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_link_libraries(inklearn_codecs PRIVATE opencv_core opencv_imgcodecs)
install(TARGETS inklearn_codecs LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
