# Package "stroke-measures": polyline measures of learnt strokes against reference medians
# (resampling, DTW, discrete Frechet, Hausdorff, turning per length, direction, optimal
# assignment of strokes to medians). Pure C++ and Eigen; used by the character pipeline's
# metrics and by the skeleton extractor's prior matching.
inklearn_add_library(inklearn_stroke_measures PRIVATE_LIBS inklearn_simd)
# sqrt without errno lets the distance loop vectorise; -ffp-contract=off keeps FMA out of its
# AVX2 and AVX-512 clones, so they round as the generic one and as Eigen's row norm (no value
# changes).
target_compile_options(inklearn_stroke_measures PRIVATE -fno-math-errno -ffp-contract=off)
