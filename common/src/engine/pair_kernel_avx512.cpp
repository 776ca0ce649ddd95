// The AVX-512 pair kernel (pair_chunk.h): eight pairs at a time in 512-bit vectors, each lane doing exactly
// the operations of PairForces::interact; the branches of the scalar loop become mask registers.
#include "engine/pair_chunk.h"

#if defined(__x86_64__)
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

namespace wetgran::engine {

namespace {

// The lanes whose byte is not 0, from eight bytes (lane 0 lowest).
inline __mmask8 byte_mask(std::uint64_t bytes) {
  const __m128i v = _mm_cvtsi64_si128(static_cast<long long>(bytes));
  return static_cast<__mmask8>(_mm_test_epi8_mask(v, v));
}

inline std::uint64_t species_bytes(const std::uint8_t* sp, const std::int32_t* idx) {
  std::uint64_t bytes = 0;
  for (int l = 0; l < 8; ++l) bytes |= static_cast<std::uint64_t>(sp[idx[l]]) << (8 * l);
  return bytes;
}

// x[idx[0..7]] (with a defined pass-through vector: GCC 12 warns on the plain gather's undefined one).
inline __m512d gather(const double* x, __m256i idx) {
  return _mm512_mask_i32gather_pd(_mm512_setzero_pd(), 0xff, idx, x, 8);
}

struct Constants {
  __m512d L, half_L, neg_half_L, offset, gap, force, zero, c00, c01, c10, c11;
  __m256i lane;  // 0, 1, ..., 7
  explicit Constants(const PairChunkInput& in)
      : L(_mm512_set1_pd(in.L)), half_L(_mm512_set1_pd(in.half_L)), neg_half_L(_mm512_set1_pd(-in.half_L)),
        offset(_mm512_set1_pd(in.offset)), gap(_mm512_set1_pd(in.rupture_gap)),
        force(_mm512_set1_pd(in.bridge_force)), zero(_mm512_setzero_pd()), c00(_mm512_set1_pd(in.c[0][0])),
        c01(_mm512_set1_pd(in.c[0][1])), c10(_mm512_set1_pd(in.c[1][0])), c11(_mm512_set1_pd(in.c[1][1])),
        lane(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)) {}
};

// The running results of a chunk.
struct Tally {
  __m512d max_overlap;
  int count = 0;
  std::int64_t formations = 0, ruptures = 0;
};

// Eight pairs: owners own[0..7], partners par[0..7], bridge flags `flags` (wet), of which the lanes in
// `valid` are real. Results at offsets m..m+7 of out; returns the new bridge flags.
template <bool kWet, bool kHertz>
inline __mmask8 eight_pairs(const PairChunkInput& in, const Constants& c, const std::int32_t* own,
                            const std::int32_t* par, std::uint64_t flags, __mmask8 valid, int m, PairChunk& out,
                            Tally& t) {
  const __m256i vi = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(own));
  const __m256i vj = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(par));
  // Separation r_j - r_i and its minimum image (LeesEdwardsBox::min_image, wrap_periodic).
  __m512d dx = _mm512_sub_pd(gather(in.x, vj), gather(in.x, vi));
  __m512d dy = _mm512_sub_pd(gather(in.y, vj), gather(in.y, vi));
  const __mmask8 right = _mm512_cmp_pd_mask(dx, c.half_L, _CMP_GT_OQ);
  const __mmask8 left = _mm512_cmp_pd_mask(dx, c.neg_half_L, _CMP_LT_OQ);
  dx = _mm512_mask_sub_pd(dx, right, dx, c.L);
  dy = _mm512_mask_sub_pd(dy, right, dy, c.offset);
  dx = _mm512_mask_add_pd(dx, left, dx, c.L);
  dy = _mm512_mask_add_pd(dy, left, dy, c.offset);
  const __mmask8 up1 = _mm512_cmp_pd_mask(dy, c.half_L, _CMP_GT_OQ);
  dy = _mm512_mask_sub_pd(dy, up1, dy, c.L);
  const __mmask8 up2 = _mm512_mask_cmp_pd_mask(up1, dy, c.half_L, _CMP_GT_OQ);
  dy = _mm512_mask_sub_pd(dy, up2, dy, c.L);
  const __mmask8 down1 = _mm512_mask_cmp_pd_mask(static_cast<__mmask8>(~up1), dy, c.neg_half_L, _CMP_LT_OQ);
  dy = _mm512_mask_add_pd(dy, down1, dy, c.L);
  const __mmask8 down2 = _mm512_mask_cmp_pd_mask(down1, dy, c.neg_half_L, _CMP_LT_OQ);
  dy = _mm512_mask_add_pd(dy, down2, dy, c.L);

  const __m512d contact =
      _mm512_add_pd(gather(in.radius, vi), gather(in.radius, vj));
  const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
  const __mmask8 bridged = kWet ? static_cast<__mmask8>(byte_mask(flags) & valid) : 0;
  const __m512d reach = kWet ? _mm512_mask_add_pd(contact, bridged, contact, c.gap) : contact;
  // Interacting unless r2 > reach^2 (a NaN interacts, as in the scalar loop).
  const __mmask8 near = _mm512_mask_cmp_pd_mask(valid, r2, _mm512_mul_pd(reach, reach), _CMP_NGT_UQ);
  const __m512d r = _mm512_sqrt_pd(r2);
  const __m512d delta = _mm512_sub_pd(contact, r);
  const __mmask8 overlap = _mm512_cmp_pd_mask(delta, c.zero, _CMP_GT_OQ);
  const __mmask8 si = byte_mask(species_bytes(in.species, own)), sj = byte_mask(species_bytes(in.species, par));
  const __m512d cij =
      _mm512_mask_blend_pd(si, _mm512_mask_blend_pd(sj, c.c00, c.c01), _mm512_mask_blend_pd(sj, c.c10, c.c11));
  const __m512d cd = _mm512_mul_pd(cij, delta);
  __m512d f = kHertz ? _mm512_maskz_mul_pd(overlap, cd, _mm512_sqrt_pd(delta)) : _mm512_maskz_mov_pd(overlap, cd);
  t.max_overlap = _mm512_mask_max_pd(t.max_overlap, static_cast<__mmask8>(overlap & near), t.max_overlap, delta);
  __mmask8 now = 0;
  if constexpr (kWet) {
    // Touching and not bridged: a bridge forms; bridged and beyond reach: it ruptures.
    const __mmask8 forms =
        _mm512_mask_cmp_pd_mask(static_cast<__mmask8>(near & ~bridged), delta, c.zero, _CMP_GE_OQ);
    const __mmask8 held = static_cast<__mmask8>(bridged | forms);
    f = _mm512_mask_sub_pd(f, held, f, c.force);
    t.formations += __builtin_popcount(forms);
    t.ruptures += __builtin_popcount(bridged & ~near & 0xff);
    now = static_cast<__mmask8>(held & near);
  }
  const __m512d f_over_r = _mm512_div_pd(f, r);
  const __m512d ex = _mm512_mul_pd(f_over_r, dx), ey = _mm512_mul_pd(f_over_r, dy);
  _mm512_storeu_pd(out.ex + m, ex);
  _mm512_storeu_pd(out.ey + m, ey);
  _mm512_storeu_pd(out.wxx + m, _mm512_mul_pd(ex, dx));
  _mm512_storeu_pd(out.wxy + m, _mm512_mul_pd(ex, dy));
  _mm512_storeu_pd(out.wyy + m, _mm512_mul_pd(ey, dy));
  const __m256i offsets = _mm256_add_epi32(_mm256_set1_epi32(m), c.lane);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.index + t.count), _mm256_maskz_compress_epi32(near, offsets));
  t.count += __builtin_popcount(near);
  return now;
}

template <bool kWet, bool kHertz>
void chunk(const PairChunkInput& in, int k_begin, int k_end, PairChunk& out) {
  const Constants c(in);
  Tally t;
  t.max_overlap = c.zero;
  const __m128i one = _mm_set1_epi8(1);
  int k = k_begin;
  for (; k + 8 <= k_end; k += 8) {
    std::uint64_t flags = 0;
    if constexpr (kWet) __builtin_memcpy(&flags, in.bridged + k, 8);
    const __mmask8 now = eight_pairs<kWet, kHertz>(in, c, in.owner + k, in.partner + k, flags, 0xff, k - k_begin, out, t);
    if constexpr (kWet) _mm_storel_epi64(reinterpret_cast<__m128i*>(in.bridged + k), _mm_maskz_mov_epi8(now, one));
  }
  if (k < k_end) {  // the last 1-7 pairs, padded with copies of the last one
    const int n = k_end - k;
    const auto valid = static_cast<__mmask8>((1u << n) - 1);
    std::int32_t own[8], par[8];
    for (int l = 0; l < 8; ++l) {
      own[l] = in.owner[k + (l < n ? l : n - 1)];
      par[l] = in.partner[k + (l < n ? l : n - 1)];
    }
    std::uint64_t flags = 0;
    if constexpr (kWet) flags = static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_maskz_loadu_epi8(valid, in.bridged + k)));
    const __mmask8 now = eight_pairs<kWet, kHertz>(in, c, own, par, flags, valid, k - k_begin, out, t);
    if constexpr (kWet) _mm_mask_storeu_epi8(in.bridged + k, valid, _mm_maskz_mov_epi8(now, one));
  }
  out.max_overlap = _mm512_reduce_max_pd(t.max_overlap);
  out.count = t.count;
  out.formations = t.formations;
  out.ruptures = t.ruptures;
}

}  // namespace

void pair_chunk_avx512(const PairChunkInput& in, int k_begin, int k_end, PairChunk& out) {
  if (in.wet)
    return in.hertz ? chunk<true, true>(in, k_begin, k_end, out) : chunk<true, false>(in, k_begin, k_end, out);
  return in.hertz ? chunk<false, true>(in, k_begin, k_end, out) : chunk<false, false>(in, k_begin, k_end, out);
}

}  // namespace wetgran::engine

#else  // not x86-64: never called (pair_kernel_supported is false)

namespace wetgran::engine {
void pair_chunk_avx512(const PairChunkInput&, int, int, PairChunk&) { __builtin_trap(); }
}  // namespace wetgran::engine

#endif
