#pragma once
/// \file simd.hpp
/// INKLEARN_IQA_CLONES: compiles the hot loops of a function twice, for AVX2/FMA machines
/// (x86-64-v3) and for generic x86-64; the dynamic loader picks the clone the CPU supports, so
/// the plugin stays portable. Elsewhere it expands to nothing. Give such functions external
/// linkage: for internal ones GCC may specialise a copy (constprop) that bypasses the dispatch.
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define INKLEARN_IQA_CLONES __attribute__((target_clones("arch=x86-64-v3", "default")))
#else
#define INKLEARN_IQA_CLONES
#endif
