#pragma once
/// \file clones.hpp
/// INKLEARN_SIMD_CLONES, put before a function definition: GCC compiles the function three times,
/// for AVX-512 machines (x86-64-v4: 8 doubles or 16 floats per vector), for AVX2/FMA machines
/// (x86-64-v3) and for generic x86-64, and the dynamic loader picks the best clone the CPU
/// supports (target_clones, an ifunc), so a package stays portable while its hot loops vectorise
/// at the CPU's width. Elsewhere (clang, other architectures) it expands to nothing.
///
/// Rules for a cloned function:
/// - Give it external linkage: GCC may specialise an internal one (constprop) into a copy that
///   bypasses the dispatch.
/// - Only what is inlined into it is cloned: write the loops in it (or in always_inline helpers).
///   Eigen's own packet code is chosen by the translation unit's flags, not by the clone.
/// - The v3 and v4 clones may contract a * b + c into an FMA, which rounds differently from the
///   generic clone, and a vectorised reduction (`#pragma omp simd reduction`) sums in as many
///   lanes as a vector holds; where a result must not depend on the CPU, compile with
///   -ffp-contract=off and reduce sums in a fixed number of lanes (plugins/gmm/src/kernels.cpp
///   does both).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define INKLEARN_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "default")))
#else
#define INKLEARN_SIMD_CLONES
#endif
