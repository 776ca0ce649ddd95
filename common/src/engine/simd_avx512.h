// The AVX-512 instruction set of the pair law and its sweep (pair_law.h, pair_sweep.h): eight pairs in a
// 512-bit vector of doubles, a mask as a mask register. Included by pair_kernel_avx512.cpp only, which is
// compiled with -mavx512f/dq/bw/vl (common/CMakeLists.txt); internal linkage, as pair_chunk.h explains.
#pragma once

// GCC 12 flags the deliberately undefined pass-through vectors inside its AVX-512 intrinsics (sqrt, extract)
// as uninitialised; the warning points into the header, so it is silenced for the header only.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wuninitialized"
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <immintrin.h>
#pragma GCC diagnostic pop
#else
#include <immintrin.h>
#endif

#include <cstddef>
#include <cstdint>

#include "engine/pair_chunk.h"

namespace wetgran::engine {
namespace {

struct Avx512Isa {
  static constexpr int kWidth = 8;
  using V = __m512d;
  using M = __mmask8;

  static V zero() { return _mm512_setzero_pd(); }
  static V set1(double a) { return _mm512_set1_pd(a); }
  static V load(const double* a) { return _mm512_loadu_pd(a); }
  static void store(double* a, V v) { _mm512_storeu_pd(a, v); }
  // a[idx[0..7]]: eight scalar loads, which are faster than a gather instruction here.
  static V gather(const double* a, const std::int32_t* idx) {
    return _mm512_set_pd(a[idx[7]], a[idx[6]], a[idx[5]], a[idx[4]], a[idx[3]], a[idx[2]], a[idx[1]], a[idx[0]]);
  }
  // The records rec + kRecordDoubles idx[l] (pair_chunk.h) of lanes l = 0..7, transposed into their four fields:
  // eight loads, four inserts, four in-lane and four cross-lane shuffles.
  static void gather_records(const double* rec, const std::int32_t* idx, V (&field)[4]) {
    const auto at = [&](int l) {
      return _mm256_load_pd(rec + kRecordDoubles * static_cast<std::ptrdiff_t>(idx[l]));
    };
    const V d04 = _mm512_insertf64x4(_mm512_castpd256_pd512(at(0)), at(4), 1);  // f0..f3 of disk 0 | of 4
    const V d15 = _mm512_insertf64x4(_mm512_castpd256_pd512(at(1)), at(5), 1);
    const V d26 = _mm512_insertf64x4(_mm512_castpd256_pd512(at(2)), at(6), 1);
    const V d37 = _mm512_insertf64x4(_mm512_castpd256_pd512(at(3)), at(7), 1);
    const V a = _mm512_unpacklo_pd(d04, d15);  // f0 0 1 | f2 0 1 | f0 4 5 | f2 4 5
    const V b = _mm512_unpackhi_pd(d04, d15);  // f1 0 1 | f3 0 1 | f1 4 5 | f3 4 5
    const V c = _mm512_unpacklo_pd(d26, d37);  // f0 2 3 | f2 2 3 | f0 6 7 | f2 6 7
    const V d = _mm512_unpackhi_pd(d26, d37);
    const __m512i lo = _mm512_setr_epi64(0, 1, 8, 9, 4, 5, 12, 13), hi = _mm512_setr_epi64(2, 3, 10, 11, 6, 7, 14, 15);
    field[0] = _mm512_permutex2var_pd(a, lo, c);
    field[1] = _mm512_permutex2var_pd(b, lo, d);
    field[2] = _mm512_permutex2var_pd(a, hi, c);
    field[3] = _mm512_permutex2var_pd(b, hi, d);
  }
  static V add(V a, V b) { return _mm512_add_pd(a, b); }
  static V sub(V a, V b) { return _mm512_sub_pd(a, b); }
  static V mul(V a, V b) { return _mm512_mul_pd(a, b); }
  static V div(V a, V b) { return _mm512_div_pd(a, b); }
  static V sqrt(V a) { return _mm512_sqrt_pd(a); }

  static M greater(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_GT_OQ); }
  static M greater_equal(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_GE_OQ); }
  static M less(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_LT_OQ); }
  static M not_greater(V a, V b) { return _mm512_cmp_pd_mask(a, b, _CMP_NGT_UQ); }  // true also for a NaN
  static M none() { return 0; }
  // Lanes 0 .. n - 1, n in [0, 8].
  static M first(int n) { return static_cast<M>((1u << n) - 1); }
  static M both(M a, M b) { return static_cast<M>(a & b); }
  static M either(M a, M b) { return static_cast<M>(a | b); }
  static M but_not(M a, M b) { return static_cast<M>(a & ~b); }  // a and not b
  static int count(M m) { return __builtin_popcount(m); }

  static V select(M m, V yes, V no) { return _mm512_mask_blend_pd(m, no, yes); }
  template <class F>
  static V where(M m, F make) {
    return _mm512_maskz_mov_pd(m, make());
  }
  static V add_where(M m, V acc, V v) { return _mm512_mask_add_pd(acc, m, acc, v); }
  static V max_where(M m, V acc, V v) { return _mm512_mask_max_pd(acc, m, acc, v); }
  static double max_of(V v) { return _mm512_reduce_max_pd(v); }

  // Masks and flag bytes (0 or 1, lane 0 first).
  static M from_bytes(const std::uint8_t* b) {
    std::uint64_t bytes;
    __builtin_memcpy(&bytes, b, kWidth);
    return bytes_mask(bytes);
  }
  static M gathered_bytes(const std::uint8_t* a, const std::int32_t* idx) {
    std::uint64_t bytes = 0;
    for (int l = 0; l < kWidth; ++l) bytes |= static_cast<std::uint64_t>(a[idx[l]]) << (8 * l);
    return bytes_mask(bytes);
  }
  static void store_bytes(std::uint8_t* b, M m) {
    _mm_storel_epi64(reinterpret_cast<__m128i*>(b), _mm_maskz_mov_epi8(m, _mm_set1_epi8(1)));
  }
  static V as_vector(M m) { return _mm512_castsi512_pd(_mm512_maskz_mov_epi64(m, _mm512_set1_epi64(-1))); }
  static M as_mask(V v) { return _mm512_test_epi64_mask(_mm512_castpd_si512(v), _mm512_castpd_si512(v)); }

  // The lanes of m, lowest first, to dst[0 ..) (kWidth values written, the rest 0), and their lane numbers
  // plus base.
  static void compress_store(double* dst, M m, V v) { _mm512_storeu_pd(dst, _mm512_maskz_compress_pd(m, v)); }
  static void compress_lanes(std::int32_t* dst, M m, int base) {
    const __m256i lanes = _mm256_add_epi32(_mm256_set1_epi32(base), _mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(dst), _mm256_maskz_compress_epi32(m, lanes));
  }

  // The inverse of the packing, for one vector of listed pairs whose first n lanes are real and whose lanes in
  // `near` took the packed positions from ex, ey, held on: the pairs' forces, (e_x, e_y) interleaved, to
  // force[0, 2n), 0 for the lanes not in near; with flags, their bridge flags to flags[0, n), 0 where not near.
  static constexpr bool kUnpacks = true;
  static void unpack_pairs(double* force, std::uint8_t* flags, M near, int n, const double* ex, const double* ey,
                           const std::uint8_t* held) {
    const M packed = first(count(near));  // the packed values this vector took (nothing past them is read)
    const V x = _mm512_maskz_expand_pd(near, _mm512_maskz_loadu_pd(packed, ex));
    const V y = _mm512_maskz_expand_pd(near, _mm512_maskz_loadu_pd(packed, ey));
    const V lo = _mm512_unpacklo_pd(x, y), hi = _mm512_unpackhi_pd(x, y);  // pairs 0, 2, 4, 6 | 1, 3, 5, 7
    const V f0 = _mm512_permutex2var_pd(lo, _mm512_setr_epi64(0, 1, 8, 9, 2, 3, 10, 11), hi);
    const V f1 = _mm512_permutex2var_pd(lo, _mm512_setr_epi64(4, 5, 12, 13, 6, 7, 14, 15), hi);
    const unsigned doubles = (1u << (2 * n)) - 1;  // 2n doubles: pairs 0..3 in f0, 4..7 in f1
    _mm512_mask_storeu_pd(force, static_cast<M>(doubles), f0);
    _mm512_mask_storeu_pd(force + kWidth, static_cast<M>(doubles >> kWidth), f1);
    if (!flags) return;
    const __m512i h = _mm512_maskz_expand_epi64(near, _mm512_cvtepu8_epi64(_mm_maskz_loadu_epi8(packed, held)));
    _mm_mask_storeu_epi8(flags, first(n), _mm512_cvtepi64_epi8(h));
  }

 private:
  // The lanes whose byte is not 0 (lane 0 lowest).
  static M bytes_mask(std::uint64_t bytes) {
    const __m128i v = _mm_cvtsi64_si128(static_cast<long long>(bytes));
    return static_cast<M>(_mm_test_epi8_mask(v, v));
  }
};

}  // namespace
}  // namespace wetgran::engine
