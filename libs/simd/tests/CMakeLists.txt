inklearn_add_test(simd_exp_tests SOURCES exp_tests.cpp LIBS inklearn_simd)
inklearn_add_test(simd_log_tests SOURCES log_tests.cpp LIBS inklearn_simd)
# As its users compile it: no FMA contraction, so the polynomial rounds as in their kernels.
target_compile_options(simd_exp_tests PRIVATE -ffp-contract=off)
target_compile_options(simd_log_tests PRIVATE -ffp-contract=off)
