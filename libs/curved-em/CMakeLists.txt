# Package "curved-em": the curved-axis (parabola) mixture EM engine with the fuzzy phase of FGMM,
# shared by the acagmm, fgmm and fgmm-ceres plugins.
inklearn_add_library(inklearn_curved_em PRIVATE_LIBS inklearn_simd)
# -fno-trapping-math lets the selects inside the loops (e.g. fuzzy C-means' distance floor) become
# blends so that those loops vectorise; -ffp-contract=off keeps FMA out of the x86-64-v3 clones so
# that they round as the generic ones (fcm_pass). Neither changes a value.
target_compile_options(inklearn_curved_em PRIVATE -fno-trapping-math -ffp-contract=off)
