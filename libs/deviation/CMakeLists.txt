# Package "deviation": deviation analysis, the per-step covariance that makes the brush draw the
# demonstrated stroke width, used by the character pipeline.
inklearn_add_library(inklearn_deviation)
