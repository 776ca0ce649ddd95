// The AVX2 pair kernel (pair_chunk.h): four pairs at a time in 256-bit vectors, each lane doing exactly the
// operations of PairForces::interact; the branches of the scalar loop become masks.
#include "engine/pair_chunk.h"

#if defined(__x86_64__)
#include <immintrin.h>

namespace wetgran::engine {

namespace {

// For each 4-bit mask, the lane numbers of its set bits, lowest first: compacts the interacting offsets.
alignas(16) constexpr std::int32_t kSetLanes[16][4] = {
    {0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {2, 0, 0, 0}, {0, 2, 0, 0}, {1, 2, 0, 0}, {0, 1, 2, 0},
    {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0}, {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};

// The four flag bytes (0 or 1, lane 0 lowest) of a 4-bit mask.
constexpr std::uint32_t flag_bytes(int bits) {
  return (bits & 1u) | (bits & 2u) << 7 | (bits & 4u) << 14 | (bits & 8u) << 21;
}

// A lane mask (all ones where the byte of that lane is not 0) from four bytes, lane 0 lowest.
inline __m256d byte_mask(std::uint32_t bytes) {
  const __m256i wide = _mm256_cvtepu8_epi64(_mm_cvtsi32_si128(static_cast<int>(bytes)));
  return _mm256_castsi256_pd(_mm256_cmpgt_epi64(wide, _mm256_setzero_si256()));
}

inline std::uint32_t species_bytes(const std::uint8_t* sp, const std::int32_t* idx) {
  return sp[idx[0]] | static_cast<std::uint32_t>(sp[idx[1]]) << 8 | static_cast<std::uint32_t>(sp[idx[2]]) << 16 |
         static_cast<std::uint32_t>(sp[idx[3]]) << 24;
}

// x[idx[0..3]] (with a defined pass-through vector: GCC 12 warns on the plain gather's undefined one).
inline __m256d gather(const double* x, __m128i idx) {
  return _mm256_mask_i32gather_pd(_mm256_setzero_pd(), x, idx, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)), 8);
}

inline __m256d select(__m256d mask, __m256d yes, __m256d no) { return _mm256_blendv_pd(no, yes, mask); }

struct Constants {
  __m256d L, half_L, neg_half_L, offset, gap, force, zero, c00, c01, c10, c11;
  explicit Constants(const PairChunkInput& in)
      : L(_mm256_set1_pd(in.L)), half_L(_mm256_set1_pd(in.half_L)), neg_half_L(_mm256_set1_pd(-in.half_L)),
        offset(_mm256_set1_pd(in.offset)), gap(_mm256_set1_pd(in.rupture_gap)),
        force(_mm256_set1_pd(in.bridge_force)), zero(_mm256_setzero_pd()), c00(_mm256_set1_pd(in.c[0][0])),
        c01(_mm256_set1_pd(in.c[0][1])), c10(_mm256_set1_pd(in.c[1][0])), c11(_mm256_set1_pd(in.c[1][1])) {}
};

// The running results of a chunk.
struct Tally {
  __m256d max_overlap;
  int count = 0;
  std::int64_t formations = 0, ruptures = 0;
};

// Four pairs: owners own[0..3], partners par[0..3], bridge flags `flags` (wet), of which the lanes in
// `valid` (bits; `valid_mask` as a vector) are real. Results at offsets m..m+3 of out; returns the new
// bridge flags as bits.
template <bool kWet, bool kHertz>
inline int four_pairs(const PairChunkInput& in, const Constants& c, const std::int32_t* own, const std::int32_t* par,
                      std::uint32_t flags, int valid, __m256d valid_mask, int m, PairChunk& out, Tally& t) {
  const __m128i vi = _mm_loadu_si128(reinterpret_cast<const __m128i*>(own));
  const __m128i vj = _mm_loadu_si128(reinterpret_cast<const __m128i*>(par));
  // Separation r_j - r_i and its minimum image (LeesEdwardsBox::min_image, wrap_periodic).
  __m256d dx = _mm256_sub_pd(gather(in.x, vj), gather(in.x, vi));
  __m256d dy = _mm256_sub_pd(gather(in.y, vj), gather(in.y, vi));
  const __m256d right = _mm256_cmp_pd(dx, c.half_L, _CMP_GT_OQ);
  const __m256d left = _mm256_cmp_pd(dx, c.neg_half_L, _CMP_LT_OQ);
  dx = select(right, _mm256_sub_pd(dx, c.L), dx);
  dy = select(right, _mm256_sub_pd(dy, c.offset), dy);
  dx = select(left, _mm256_add_pd(dx, c.L), dx);
  dy = select(left, _mm256_add_pd(dy, c.offset), dy);
  const __m256d up1 = _mm256_cmp_pd(dy, c.half_L, _CMP_GT_OQ);
  dy = select(up1, _mm256_sub_pd(dy, c.L), dy);
  const __m256d up2 = _mm256_and_pd(up1, _mm256_cmp_pd(dy, c.half_L, _CMP_GT_OQ));
  dy = select(up2, _mm256_sub_pd(dy, c.L), dy);
  const __m256d down1 = _mm256_andnot_pd(up1, _mm256_cmp_pd(dy, c.neg_half_L, _CMP_LT_OQ));
  dy = select(down1, _mm256_add_pd(dy, c.L), dy);
  const __m256d down2 = _mm256_and_pd(down1, _mm256_cmp_pd(dy, c.neg_half_L, _CMP_LT_OQ));
  dy = select(down2, _mm256_add_pd(dy, c.L), dy);

  const __m256d contact =
      _mm256_add_pd(gather(in.radius, vi), gather(in.radius, vj));
  const __m256d r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
  const __m256d bridged = kWet ? byte_mask(flags) : c.zero;
  const __m256d reach = kWet ? select(bridged, _mm256_add_pd(contact, c.gap), contact) : contact;
  // Interacting unless r2 > reach^2 (a NaN interacts, as in the scalar loop).
  const __m256d near = _mm256_cmp_pd(r2, _mm256_mul_pd(reach, reach), _CMP_NGT_UQ);
  const __m256d r = _mm256_sqrt_pd(r2);
  const __m256d delta = _mm256_sub_pd(contact, r);
  const __m256d overlap = _mm256_cmp_pd(delta, c.zero, _CMP_GT_OQ);
  const __m256d si = byte_mask(species_bytes(in.species, own)), sj = byte_mask(species_bytes(in.species, par));
  const __m256d cij = select(si, select(sj, c.c11, c.c10), select(sj, c.c01, c.c00));
  const __m256d cd = _mm256_mul_pd(cij, delta);
  __m256d f = _mm256_and_pd(overlap, kHertz ? _mm256_mul_pd(cd, _mm256_sqrt_pd(delta)) : cd);
  t.max_overlap = _mm256_max_pd(t.max_overlap, _mm256_and_pd(_mm256_and_pd(overlap, near), _mm256_and_pd(valid_mask, delta)));
  const int near_bits = _mm256_movemask_pd(near) & valid;
  int flag_bits = 0;
  if constexpr (kWet) {
    // Touching and not bridged: a bridge forms; bridged and beyond reach: it ruptures.
    const __m256d forms = _mm256_andnot_pd(bridged, _mm256_and_pd(near, _mm256_cmp_pd(delta, c.zero, _CMP_GE_OQ)));
    const __m256d now = _mm256_or_pd(bridged, forms);
    f = select(now, _mm256_sub_pd(f, c.force), f);
    const int bridged_bits = _mm256_movemask_pd(bridged) & valid;
    t.formations += __builtin_popcount(_mm256_movemask_pd(forms) & valid);
    t.ruptures += __builtin_popcount(bridged_bits & ~near_bits);
    flag_bits = _mm256_movemask_pd(now) & near_bits;
  }
  const __m256d f_over_r = _mm256_div_pd(f, r);
  const __m256d ex = _mm256_mul_pd(f_over_r, dx), ey = _mm256_mul_pd(f_over_r, dy);
  _mm256_storeu_pd(out.ex + m, ex);
  _mm256_storeu_pd(out.ey + m, ey);
  _mm256_storeu_pd(out.wxx + m, _mm256_mul_pd(ex, dx));
  _mm256_storeu_pd(out.wxy + m, _mm256_mul_pd(ex, dy));
  _mm256_storeu_pd(out.wyy + m, _mm256_mul_pd(ey, dy));
  const __m128i lanes = _mm_load_si128(reinterpret_cast<const __m128i*>(kSetLanes[near_bits]));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.index + t.count), _mm_add_epi32(_mm_set1_epi32(m), lanes));
  t.count += __builtin_popcount(near_bits);
  return flag_bits;
}

template <bool kWet, bool kHertz>
void chunk(const PairChunkInput& in, int k_begin, int k_end, PairChunk& out) {
  const Constants c(in);
  Tally t;
  t.max_overlap = c.zero;
  const __m256d all = _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
  int k = k_begin;
  for (; k + 4 <= k_end; k += 4) {
    std::uint32_t flags = 0;
    if constexpr (kWet) __builtin_memcpy(&flags, in.bridged + k, 4);
    const int now = four_pairs<kWet, kHertz>(in, c, in.owner + k, in.partner + k, flags, 0xf, all, k - k_begin, out, t);
    if constexpr (kWet) {
      const std::uint32_t bytes = flag_bytes(now);
      __builtin_memcpy(in.bridged + k, &bytes, 4);
    }
  }
  if (k < k_end) {  // the last 1-3 pairs, padded with copies of the last one
    const int n = k_end - k;
    std::int32_t own[4], par[4];
    std::uint32_t flags = 0;
    for (int l = 0; l < 4; ++l) {
      own[l] = in.owner[k + (l < n ? l : n - 1)];
      par[l] = in.partner[k + (l < n ? l : n - 1)];
      if (kWet && l < n) flags |= static_cast<std::uint32_t>(in.bridged[k + l]) << (8 * l);
    }
    const int valid = (1 << n) - 1;
    const __m256d valid_mask = byte_mask(flag_bytes(valid));
    const int now = four_pairs<kWet, kHertz>(in, c, own, par, flags, valid, valid_mask, k - k_begin, out, t);
    if constexpr (kWet)
      for (int l = 0; l < n; ++l) in.bridged[k + l] = static_cast<std::uint8_t>((now >> l) & 1);
  }
  const __m128d half = _mm_max_pd(_mm256_castpd256_pd128(t.max_overlap), _mm256_extractf128_pd(t.max_overlap, 1));
  out.max_overlap = _mm_cvtsd_f64(_mm_max_sd(half, _mm_unpackhi_pd(half, half)));
  out.count = t.count;
  out.formations = t.formations;
  out.ruptures = t.ruptures;
}

}  // namespace

void pair_chunk_avx2(const PairChunkInput& in, int k_begin, int k_end, PairChunk& out) {
  if (in.wet)
    return in.hertz ? chunk<true, true>(in, k_begin, k_end, out) : chunk<true, false>(in, k_begin, k_end, out);
  return in.hertz ? chunk<false, true>(in, k_begin, k_end, out) : chunk<false, false>(in, k_begin, k_end, out);
}

}  // namespace wetgran::engine

#else  // not x86-64: never called (pair_kernel_supported is false)

namespace wetgran::engine {
void pair_chunk_avx2(const PairChunkInput&, int, int, PairChunk&) { __builtin_trap(); }
}  // namespace wetgran::engine

#endif
