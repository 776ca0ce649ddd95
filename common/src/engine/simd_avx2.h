// The AVX2 instruction set of the pair law and its sweep (pair_law.h, pair_sweep.h): four pairs in a 256-bit
// vector of doubles, a mask as a vector of all-ones or zero lanes. Included by pair_kernel_avx2.cpp only,
// which is compiled with -mavx2 (common/CMakeLists.txt); internal linkage, as pair_chunk.h explains.
#pragma once

#include <immintrin.h>

#include <cstddef>
#include <cstdint>

#include "engine/pair_chunk.h"

namespace wetgran::engine {
namespace {

// For each 4-bit mask, the lanes of its set bits, lowest first (the rest 0), as lane numbers and as the
// 32-bit halves of doubles.
struct PackTable {
  alignas(32) std::int32_t halves[16][8];
  alignas(16) std::int32_t lanes[16][4];
  constexpr PackTable() : halves(), lanes() {
    for (int mask = 0; mask < 16; ++mask) {
      int n = 0;
      for (int l = 0; l < 4; ++l)
        if (mask >> l & 1) lanes[mask][n++] = l;
      for (int l = 0; l < 4; ++l) {
        halves[mask][2 * l] = 2 * lanes[mask][l];
        halves[mask][2 * l + 1] = 2 * lanes[mask][l] + 1;
      }
    }
  }
};
constexpr PackTable kPack{};

struct Avx2Isa {
  static constexpr int kWidth = 4;
  using V = __m256d;
  using M = __m256d;
  // No unpacking of the packed pairs' forces (pair_sweep.h): the sweep stores them pair by pair.
  static constexpr bool kUnpacks = false;

  static V zero() { return _mm256_setzero_pd(); }
  static V set1(double a) { return _mm256_set1_pd(a); }
  static V load(const double* a) { return _mm256_loadu_pd(a); }
  static void store(double* a, V v) { _mm256_storeu_pd(a, v); }
  // a[idx[0..3]]: four scalar loads, which are faster than a gather instruction here.
  static V gather(const double* a, const std::int32_t* idx) { return _mm256_set_pd(a[idx[3]], a[idx[2]], a[idx[1]], a[idx[0]]); }
  // The records rec + kRecordDoubles idx[l] (pair_chunk.h) of lanes l = 0..3, transposed into their four fields.
  static void gather_records(const double* rec, const std::int32_t* idx, V (&field)[4]) {
    const auto at = [&](int l) {
      return _mm256_load_pd(rec + kRecordDoubles * static_cast<std::ptrdiff_t>(idx[l]));
    };
    const V r0 = at(0), r1 = at(1), r2 = at(2), r3 = at(3);
    const V a = _mm256_unpacklo_pd(r0, r1), b = _mm256_unpackhi_pd(r0, r1);  // f0 0 1 | f2 0 1; f1 0 1 | f3 0 1
    const V c = _mm256_unpacklo_pd(r2, r3), d = _mm256_unpackhi_pd(r2, r3);
    field[0] = _mm256_permute2f128_pd(a, c, 0x20);
    field[1] = _mm256_permute2f128_pd(b, d, 0x20);
    field[2] = _mm256_permute2f128_pd(a, c, 0x31);
    field[3] = _mm256_permute2f128_pd(b, d, 0x31);
  }
  static V add(V a, V b) { return _mm256_add_pd(a, b); }
  static V sub(V a, V b) { return _mm256_sub_pd(a, b); }
  static V mul(V a, V b) { return _mm256_mul_pd(a, b); }
  static V div(V a, V b) { return _mm256_div_pd(a, b); }
  static V sqrt(V a) { return _mm256_sqrt_pd(a); }

  static M greater(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GT_OQ); }
  static M greater_equal(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_GE_OQ); }
  static M less(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_LT_OQ); }
  static M not_greater(V a, V b) { return _mm256_cmp_pd(a, b, _CMP_NGT_UQ); }  // true also for a NaN
  static M none() { return _mm256_setzero_pd(); }
  // Lanes 0 .. n - 1, n in [0, 4].
  static M first(int n) { return bytes_mask(flag_bytes((1 << n) - 1)); }
  static M both(M a, M b) { return _mm256_and_pd(a, b); }
  static M either(M a, M b) { return _mm256_or_pd(a, b); }
  static M but_not(M a, M b) { return _mm256_andnot_pd(b, a); }  // a and not b
  static int bits(M m) { return _mm256_movemask_pd(m); }
  static int count(M m) { return __builtin_popcount(bits(m)); }

  static V select(M m, V yes, V no) { return _mm256_blendv_pd(no, yes, m); }
  template <class F>
  static V where(M m, F make) {
    return _mm256_and_pd(m, make());
  }
  // acc + v where m, acc elsewhere (adding +0, which leaves a sum that is never -0 as it is).
  static V add_where(M m, V acc, V v) { return _mm256_add_pd(acc, _mm256_and_pd(m, v)); }
  // max(acc, v) where m, for acc >= 0.
  static V max_where(M m, V acc, V v) { return _mm256_max_pd(acc, _mm256_and_pd(m, v)); }
  static double max_of(V v) {
    const __m128d half = _mm_max_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
    return _mm_cvtsd_f64(_mm_max_sd(half, _mm_unpackhi_pd(half, half)));
  }

  // Masks and flag bytes (0 or 1, lane 0 first).
  static M from_bytes(const std::uint8_t* b) {
    std::uint32_t bytes;
    __builtin_memcpy(&bytes, b, kWidth);
    return bytes_mask(bytes);
  }
  static M gathered_bytes(const std::uint8_t* a, const std::int32_t* idx) {
    return bytes_mask(a[idx[0]] | static_cast<std::uint32_t>(a[idx[1]]) << 8 |
                      static_cast<std::uint32_t>(a[idx[2]]) << 16 | static_cast<std::uint32_t>(a[idx[3]]) << 24);
  }
  static void store_bytes(std::uint8_t* b, M m) {
    const std::uint32_t bytes = flag_bytes(bits(m));
    __builtin_memcpy(b, &bytes, kWidth);
  }
  static V as_vector(M m) { return m; }
  static M as_mask(V v) { return v; }

  // The lanes of m, lowest first, to dst[0 ..) (kWidth values written, the rest 0), and their lane numbers
  // plus base.
  static void compress_store(double* dst, M m, V v) {
    const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(kPack.halves[bits(m)]));
    _mm256_storeu_pd(dst, _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), perm)));
  }
  static void compress_lanes(std::int32_t* dst, M m, int base) {
    const __m128i lanes = _mm_load_si128(reinterpret_cast<const __m128i*>(kPack.lanes[bits(m)]));
    _mm_storeu_si128(reinterpret_cast<__m128i*>(dst), _mm_add_epi32(_mm_set1_epi32(base), lanes));
  }

 private:
  // The four flag bytes of a 4-bit mask, lane 0 lowest.
  static constexpr std::uint32_t flag_bytes(int bits) {
    return (bits & 1u) | (bits & 2u) << 7 | (bits & 4u) << 14 | (bits & 8u) << 21;
  }
  // All ones in the lanes whose byte is not 0.
  static M bytes_mask(std::uint32_t bytes) {
    const __m256i wide = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(static_cast<int>(bytes)));
    return _mm256_castsi256_pd(_mm256_cmpgt_epi64(wide, _mm256_setzero_si256()));
  }
};

}  // namespace
}  // namespace wetgran::engine
