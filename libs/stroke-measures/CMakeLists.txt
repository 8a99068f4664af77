# Package "stroke-measures": polyline measures of learnt strokes against reference medians
# (resampling, DTW, discrete Frechet, Hausdorff, turning per length, direction, optimal
# assignment of strokes to medians). Pure C++ and Eigen; used by the character pipeline's
# metrics and by the skeleton extractor's prior matching.
inklearn_add_library(inklearn_stroke_measures)
