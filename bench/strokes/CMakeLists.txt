# Stroke benchmarks (JSON lines on stdout, a Markdown summary with --summary):
#   render_check     the glyph renderer against reference PNGs (ink IoU), or over a whole data set
#   skeleton_bench   the skeleton extractor against the true medians of the hanzi data
# They read PNGs with OpenCV's codecs; the code under test (the glyph package and the plugins)
# is the same as in the pipeline.
add_executable(render_check render_check.cpp char_files.cpp)
target_link_libraries(render_check PRIVATE inklearn_glyph opencv_core opencv_imgcodecs CLI11::CLI11)

add_executable(skeleton_bench skeleton_bench.cpp stroke_metrics.cpp char_files.cpp)
target_link_libraries(skeleton_bench PRIVATE inklearn_glyph inklearn_stroke_measures opencv_core opencv_imgcodecs opencv_imgproc CLI11::CLI11)
target_compile_definitions(skeleton_bench PRIVATE INKLEARN_PLUGIN_DIR="${INKLEARN_PLUGIN_DIR}")
if(TARGET skeleton)
  add_dependencies(skeleton_bench skeleton)
endif()
