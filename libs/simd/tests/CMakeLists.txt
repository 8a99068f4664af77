inklearn_add_test(simd_math_tests SOURCES math_tests.cpp LIBS inklearn_simd)
# As their users compile them: no FMA contraction, so the polynomials round as in their kernels.
target_compile_options(simd_math_tests PRIVATE -ffp-contract=off)
