# Package "curved-em": the curved-axis (parabola) mixture EM engine with the fuzzy phase of FGMM,
# shared by the acagmm, fgmm and fgmm-ceres plugins.
inklearn_add_library(inklearn_curved_em)
# Lets the selects inside per-component loops (e.g. fuzzy C-means' distance floor) become blends so
# that those loops vectorise; no value changes.
target_compile_options(inklearn_curved_em PRIVATE -fno-trapping-math)
