// WETGRAN_CLONES: a loop function compiled for AVX-512, AVX2 and baseline x86-64, the loader picking the one
// the CPU runs (GCC's target_clones), so that its loops vectorise where the CPU allows. A file that uses it is
// compiled with -ffp-contract=off (common/CMakeLists.txt): every clone then does the scalar expression's
// operations in its order, with no fused multiply-add, and all give the same bits. Elsewhere: plain functions.
#pragma once

#if defined(__x86_64__) && defined(__GNUC__)
#define WETGRAN_CLONES __attribute__((target_clones("avx512f", "avx2", "default")))
#else
#define WETGRAN_CLONES
#endif
