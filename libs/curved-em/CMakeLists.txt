# Package "curved-em": the curved-axis (parabola) mixture EM engine with the fuzzy phase of FGMM,
# shared by the acagmm, fgmm and fgmm-ceres plugins.
inklearn_add_library(inklearn_curved_em)
