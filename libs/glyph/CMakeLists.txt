# Package "glyph": hanzi-writer-data documents (SVG stroke paths, medians), outline flattening,
# geometry tests and the anti-aliased rasteriser. Pure C++ and Eigen.
inklearn_add_library(inklearn_glyph)
