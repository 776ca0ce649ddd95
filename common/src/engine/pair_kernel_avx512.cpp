// The AVX-512 pair kernel (pair_chunk.h): eight pairs at a time in 512-bit vectors, each lane doing exactly
// the operations of PairForces::interact; the branches of the scalar loop become mask registers; the virial
// lanes of summation_order.h are the vectors' lanes. Two passes
// over a chunk: the separations, for every listed pair, packing the interacting ones together; then the
// forces (two square roots and a division, the costly part), for the interacting pairs only.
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

constexpr int kLanes = 8;

// The lanes whose byte is not 0, from eight bytes (lane 0 lowest).
inline __mmask8 byte_mask(std::uint64_t bytes) {
  const __m128i v = _mm_cvtsi64_si128(static_cast<long long>(bytes));
  return static_cast<__mmask8>(_mm_test_epi8_mask(v, v));
}

inline std::uint64_t species_bytes(const std::uint8_t* sp, const std::int32_t* idx) {
  std::uint64_t bytes = 0;
  for (int l = 0; l < kLanes; ++l) bytes |= static_cast<std::uint64_t>(sp[idx[l]]) << (8 * l);
  return bytes;
}

// a[idx[0..7]]: eight scalar loads, which are faster than a gather instruction here.
inline __m512d load8(const double* a, const std::int32_t* idx) {
  return _mm512_set_pd(a[idx[7]], a[idx[6]], a[idx[5]], a[idx[4]], a[idx[3]], a[idx[2]], a[idx[1]], a[idx[0]]);
}

inline __mmask8 first_lanes(int n) { return static_cast<__mmask8>((1u << n) - 1); }

// The interacting pairs of a chunk after the first pass, packed: separation, r^2, R_i + R_j, C_ij and
// whether bridged before this evaluation (all ones or 0).
struct Near {
  double dx[PairResults::kPairs + kLanes], dy[PairResults::kPairs + kLanes], r2[PairResults::kPairs + kLanes];
  double contact[PairResults::kPairs + kLanes], cij[PairResults::kPairs + kLanes], bridged[PairResults::kPairs + kLanes];
};

struct Constants {
  __m512d L, half_L, neg_half_L, offset, gap, force, zero, c00, c01, c10, c11, ones;
  __m256i lane;  // 0, 1, ..., 7
  explicit Constants(const PairSweepInput& in)
      : L(_mm512_set1_pd(in.L)), half_L(_mm512_set1_pd(in.half_L)), neg_half_L(_mm512_set1_pd(-in.half_L)),
        offset(_mm512_set1_pd(in.offset)), gap(_mm512_set1_pd(in.rupture_gap)),
        force(_mm512_set1_pd(in.bridge_force)), zero(_mm512_setzero_pd()), c00(_mm512_set1_pd(in.c[0][0])),
        c01(_mm512_set1_pd(in.c[0][1])), c10(_mm512_set1_pd(in.c[1][0])), c11(_mm512_set1_pd(in.c[1][1])),
        ones(_mm512_castsi512_pd(_mm512_set1_epi64(-1))), lane(_mm256_setr_epi32(0, 1, 2, 3, 4, 5, 6, 7)) {}
};

// First pass, eight pairs from list offset m (owners own[0..7], partners par[0..7], of which the lanes in
// `valid` are real): appends the interacting ones to `near` at out.count, counts the ruptures, returns
// the pairs' bridge flags as this pass leaves them (bridged and interacting).
template <bool kWet>
inline __mmask8 separations(const PairSweepInput& in, const Constants& c, const std::int32_t* own,
                            const std::int32_t* par, std::uint64_t flags, __mmask8 valid, int m, Near& near,
                            PairResults& out, std::int64_t& ruptures) {
  // Separation r_j - r_i and its minimum image (LeesEdwardsBox::min_image, wrap_periodic).
  __m512d dx = _mm512_sub_pd(load8(in.x, par), load8(in.x, own));
  __m512d dy = _mm512_sub_pd(load8(in.y, par), load8(in.y, own));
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

  const __m512d contact = _mm512_add_pd(load8(in.radius, own), load8(in.radius, par));
  const __m512d r2 = _mm512_add_pd(_mm512_mul_pd(dx, dx), _mm512_mul_pd(dy, dy));
  const __mmask8 bridged = kWet ? static_cast<__mmask8>(byte_mask(flags) & valid) : 0;
  const __m512d reach = kWet ? _mm512_mask_add_pd(contact, bridged, contact, c.gap) : contact;
  // Interacting unless r2 > reach^2 (a NaN interacts, as in the scalar loop).
  const __mmask8 is_near = _mm512_mask_cmp_pd_mask(valid, r2, _mm512_mul_pd(reach, reach), _CMP_NGT_UQ);
  const __mmask8 si = byte_mask(species_bytes(in.species, own)), sj = byte_mask(species_bytes(in.species, par));
  const __m512d cij =
      _mm512_mask_blend_pd(si, _mm512_mask_blend_pd(sj, c.c00, c.c01), _mm512_mask_blend_pd(sj, c.c10, c.c11));
  const int n = out.count;
  _mm512_storeu_pd(near.dx + n, _mm512_maskz_compress_pd(is_near, dx));
  _mm512_storeu_pd(near.dy + n, _mm512_maskz_compress_pd(is_near, dy));
  _mm512_storeu_pd(near.r2 + n, _mm512_maskz_compress_pd(is_near, r2));
  _mm512_storeu_pd(near.contact + n, _mm512_maskz_compress_pd(is_near, contact));
  _mm512_storeu_pd(near.cij + n, _mm512_maskz_compress_pd(is_near, cij));
  if constexpr (kWet) _mm512_storeu_pd(near.bridged + n, _mm512_maskz_compress_pd(is_near, _mm512_maskz_mov_pd(bridged, c.ones)));
  const __m256i offsets = _mm256_add_epi32(_mm256_set1_epi32(m), c.lane);
  _mm256_storeu_si256(reinterpret_cast<__m256i*>(out.index + n), _mm256_maskz_compress_epi32(is_near, offsets));
  out.count = n + __builtin_popcount(is_near);
  // Bridged and beyond reach: the bridge ruptures.
  if constexpr (kWet) ruptures += __builtin_popcount(bridged & ~is_near & 0xff);
  return static_cast<__mmask8>(bridged & is_near);
}

// Second pass, eight interacting pairs from packed position n (the lanes in `valid` are real).
template <bool kWet, bool kHertz>
inline void forces(const Constants& c, const Near& near, int n, __mmask8 valid, __m512d& max_overlap,
                   __m512d (&virial)[3], PairResults& out, std::int64_t& formations) {
  const __m512d dx = _mm512_loadu_pd(near.dx + n), dy = _mm512_loadu_pd(near.dy + n);
  const __m512d r = _mm512_sqrt_pd(_mm512_loadu_pd(near.r2 + n));
  const __m512d delta = _mm512_sub_pd(_mm512_loadu_pd(near.contact + n), r);
  const __mmask8 overlap = _mm512_cmp_pd_mask(delta, c.zero, _CMP_GT_OQ);
  const __m512d cd = _mm512_mul_pd(_mm512_loadu_pd(near.cij + n), delta);
  __m512d f = kHertz ? _mm512_maskz_mul_pd(overlap, cd, _mm512_sqrt_pd(delta)) : _mm512_maskz_mov_pd(overlap, cd);
  max_overlap = _mm512_mask_max_pd(max_overlap, static_cast<__mmask8>(overlap & valid), max_overlap, delta);
  if constexpr (kWet) {
    // Touching and not bridged: a bridge forms.
    const __mmask8 bridged = _mm512_test_epi64_mask(_mm512_castpd_si512(_mm512_loadu_pd(near.bridged + n)),
                                                    _mm512_castpd_si512(c.ones));
    const __mmask8 forms = _mm512_mask_cmp_pd_mask(static_cast<__mmask8>(~bridged), delta, c.zero, _CMP_GE_OQ);
    const __mmask8 held = static_cast<__mmask8>(bridged | forms);
    f = _mm512_mask_sub_pd(f, held, f, c.force);
    formations += __builtin_popcount(forms & valid);
    _mm_storel_epi64(reinterpret_cast<__m128i*>(out.held + n), _mm_maskz_mov_epi8(held, _mm_set1_epi8(1)));
  }
  const __m512d f_over_r = _mm512_div_pd(f, r);
  const __m512d ex = _mm512_mul_pd(f_over_r, dx), ey = _mm512_mul_pd(f_over_r, dy);
  _mm512_storeu_pd(out.ex + n, ex);
  _mm512_storeu_pd(out.ey + n, ey);
  // Packed pair n is lane n mod 8 of the virial sums (summation_order.h): the vector's own lane.
  virial[0] = _mm512_mask_add_pd(virial[0], valid, virial[0], _mm512_mul_pd(ex, dx));
  virial[1] = _mm512_mask_add_pd(virial[1], valid, virial[1], _mm512_mul_pd(ex, dy));
  virial[2] = _mm512_mask_add_pd(virial[2], valid, virial[2], _mm512_mul_pd(ey, dy));
}

template <bool kWet, bool kHertz>
void sweep(const PairSweepInput& in, int k_begin, int k_end, PairSweepSums& s) {
  const Constants c(in);
  Near near;
  PairResults out;
  __m512d max_overlap = c.zero;
  __m512d virial[3] = {c.zero, c.zero, c.zero};
  s.formations = 0;
  s.ruptures = 0;
  std::uint8_t* const flags = in.bridged;
  for (int k0 = k_begin; k0 < k_end; k0 += PairResults::kPairs) {
    const int k1 = k0 + PairResults::kPairs < k_end ? k0 + PairResults::kPairs : k_end;
    clear_pair_forces(in, k0, k1);
    out.count = 0;
    int k = k0;
    for (; k + kLanes <= k1; k += kLanes) {
      std::uint64_t bytes = 0;
      if constexpr (kWet) __builtin_memcpy(&bytes, flags + k, kLanes);
      const __mmask8 kept =
          separations<kWet>(in, c, in.owner + k, in.partner + k, bytes, 0xff, k - k0, near, out, s.ruptures);
      if constexpr (kWet)
        _mm_storel_epi64(reinterpret_cast<__m128i*>(flags + k), _mm_maskz_mov_epi8(kept, _mm_set1_epi8(1)));
    }
    if (k < k1) {  // the last 1-7 pairs, padded with copies of the last one
      const int n = k1 - k;
      const __mmask8 valid = first_lanes(n);
      std::int32_t own[kLanes], par[kLanes];
      for (int l = 0; l < kLanes; ++l) {
        own[l] = in.owner[k + (l < n ? l : n - 1)];
        par[l] = in.partner[k + (l < n ? l : n - 1)];
      }
      std::uint64_t bytes = 0;
      if constexpr (kWet)
        bytes = static_cast<std::uint64_t>(_mm_cvtsi128_si64(_mm_maskz_loadu_epi8(valid, flags + k)));
      const __mmask8 kept = separations<kWet>(in, c, own, par, bytes, valid, k - k0, near, out, s.ruptures);
      if constexpr (kWet) _mm_mask_storeu_epi8(flags + k, valid, _mm_maskz_mov_epi8(kept, _mm_set1_epi8(1)));
    }
    // Zeros past the last packed pair, so that the second pass's last vector reads defined numbers.
    double* const packed[] = {near.dx, near.dy, near.r2, near.contact, near.cij, near.bridged};
    for (double* a : packed) _mm512_storeu_pd(a + out.count, c.zero);
    // The forces of each group of eight, and the stores of the group before it, which run while the square
    // roots and the division are under way.
    for (int n = 0; n < out.count; n += kLanes) {
      const __mmask8 valid = out.count - n >= kLanes ? 0xff : first_lanes(out.count - n);
      forces<kWet, kHertz>(c, near, n, valid, max_overlap, virial, out, s.formations);
      if (n > 0) store_pairs<kWet>(in, k0, out, n - kLanes, n);
    }
    if (out.count > 0) store_pairs<kWet>(in, k0, out, (out.count - 1) / kLanes * kLanes, out.count);
  }
  _mm512_storeu_pd(s.virial.wxx, virial[0]);
  _mm512_storeu_pd(s.virial.wxy, virial[1]);
  _mm512_storeu_pd(s.virial.wyy, virial[2]);
  s.max_overlap = _mm512_reduce_max_pd(max_overlap);
}

}  // namespace

void pair_sweep_avx512(const PairSweepInput& in, int k_begin, int k_end, PairSweepSums& s) {
  if (in.wet) return in.hertz ? sweep<true, true>(in, k_begin, k_end, s) : sweep<true, false>(in, k_begin, k_end, s);
  return in.hertz ? sweep<false, true>(in, k_begin, k_end, s) : sweep<false, false>(in, k_begin, k_end, s);
}

}  // namespace wetgran::engine

#else  // not x86-64: never called (pair_kernel_supported is false)

namespace wetgran::engine {
void pair_sweep_avx512(const PairSweepInput&, int, int, PairSweepSums&) { __builtin_trap(); }
}  // namespace wetgran::engine

#endif
