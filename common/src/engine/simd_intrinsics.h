// <immintrin.h> for the vector kernels' instruction-set wrappers (simd_avx2.h, simd_avx512.h). GCC 12 flags
// the deliberately undefined pass-through vectors inside its intrinsics (gathers, sqrt, extract) as
// uninitialised; the warning points into the header, so it is silenced for the header only.
#pragma once

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#else
#include <immintrin.h>
#endif
