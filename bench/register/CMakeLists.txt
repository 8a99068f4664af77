# Registration benchmark (JSON lines on stdout): the registration engine of libs/registration on
# "another hand" deformations of a data folder's characters (with ground truth), on the wrong
# character's prior, and on LXGW WenKai renderings. See README.md.
add_executable(register_bench register_bench.cpp ../strokes/char_files.cpp)
target_include_directories(register_bench PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../strokes)
target_link_libraries(register_bench PRIVATE inklearn_registration CLI11::CLI11)

add_executable(register_figure figure.cpp)
target_link_libraries(register_figure PRIVATE inklearn_registration opencv_imgcodecs opencv_imgproc CLI11::CLI11)
