// The AVX2 pair kernel (pair_chunk.h): four pairs at a time in 256-bit vectors, each lane doing exactly the
// operations of PairForces::interact; the branches of the scalar loop become masks. Two passes over a chunk:
// the separations, for every listed pair, packing the interacting ones together; then the forces (two
// square roots and a division, the costly part), for the interacting pairs only.
#include "engine/pair_chunk.h"

#if defined(__x86_64__)
#include <immintrin.h>

namespace wetgran::engine {

namespace {

constexpr int kLanes = 4;

// For each 4-bit mask, the lanes of its set bits, lowest first (the rest 0): packs the interacting pairs,
// as lane numbers (kSetLanes) and as the 32-bit halves of doubles (kPackDoubles).
alignas(16) constexpr std::int32_t kSetLanes[16][4] = {
    {0, 0, 0, 0}, {0, 0, 0, 0}, {1, 0, 0, 0}, {0, 1, 0, 0}, {2, 0, 0, 0}, {0, 2, 0, 0}, {1, 2, 0, 0}, {0, 1, 2, 0},
    {3, 0, 0, 0}, {0, 3, 0, 0}, {1, 3, 0, 0}, {0, 1, 3, 0}, {2, 3, 0, 0}, {0, 2, 3, 0}, {1, 2, 3, 0}, {0, 1, 2, 3}};
struct PackTable {
  alignas(32) std::int32_t halves[16][8];
  constexpr PackTable() : halves() {
    for (int mask = 0; mask < 16; ++mask)
      for (int l = 0; l < 4; ++l) {
        halves[mask][2 * l] = 2 * kSetLanes[mask][l];
        halves[mask][2 * l + 1] = 2 * kSetLanes[mask][l] + 1;
      }
  }
};
constexpr PackTable kPackDoubles;

inline __m256d pack(__m256d v, int mask) {
  const __m256i perm = _mm256_load_si256(reinterpret_cast<const __m256i*>(kPackDoubles.halves[mask]));
  return _mm256_castps_pd(_mm256_permutevar8x32_ps(_mm256_castpd_ps(v), perm));
}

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

// a[idx[0..3]]: four scalar loads, which are faster than a gather instruction here.
inline __m256d load4(const double* a, const std::int32_t* idx) {
  return _mm256_set_pd(a[idx[3]], a[idx[2]], a[idx[1]], a[idx[0]]);
}

inline __m256d select(__m256d mask, __m256d yes, __m256d no) { return _mm256_blendv_pd(no, yes, mask); }

// The interacting pairs of a chunk after the first pass, packed: separation, r^2, R_i + R_j, C_ij and
// whether bridged before this evaluation (all ones or 0).
struct Near {
  double dx[PairResults::kPairs + kLanes], dy[PairResults::kPairs + kLanes], r2[PairResults::kPairs + kLanes];
  double contact[PairResults::kPairs + kLanes], cij[PairResults::kPairs + kLanes], bridged[PairResults::kPairs + kLanes];
};

struct Constants {
  __m256d L, half_L, neg_half_L, offset, gap, force, zero, c00, c01, c10, c11;
  explicit Constants(const PairSweepInput& in)
      : L(_mm256_set1_pd(in.L)), half_L(_mm256_set1_pd(in.half_L)), neg_half_L(_mm256_set1_pd(-in.half_L)),
        offset(_mm256_set1_pd(in.offset)), gap(_mm256_set1_pd(in.rupture_gap)),
        force(_mm256_set1_pd(in.bridge_force)), zero(_mm256_setzero_pd()), c00(_mm256_set1_pd(in.c[0][0])),
        c01(_mm256_set1_pd(in.c[0][1])), c10(_mm256_set1_pd(in.c[1][0])), c11(_mm256_set1_pd(in.c[1][1])) {}
};

// First pass, four pairs from list offset m (owners own[0..3], partners par[0..3], of which the lanes in
// `valid` are real): appends the interacting ones to `near` at out.count, counts the ruptures, returns
// the pairs' bridge flags as this pass leaves them (bridged and interacting), as bits.
template <bool kWet>
inline int separations(const PairSweepInput& in, const Constants& c, const std::int32_t* own, const std::int32_t* par,
                       std::uint32_t flags, int valid, int m, Near& near, PairResults& out,
                       std::int64_t& ruptures) {
  // Separation r_j - r_i and its minimum image (LeesEdwardsBox::min_image, wrap_periodic).
  __m256d dx = _mm256_sub_pd(load4(in.x, par), load4(in.x, own));
  __m256d dy = _mm256_sub_pd(load4(in.y, par), load4(in.y, own));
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

  const __m256d contact = _mm256_add_pd(load4(in.radius, own), load4(in.radius, par));
  const __m256d r2 = _mm256_add_pd(_mm256_mul_pd(dx, dx), _mm256_mul_pd(dy, dy));
  const __m256d bridged = kWet ? byte_mask(flags) : c.zero;
  const __m256d reach = kWet ? select(bridged, _mm256_add_pd(contact, c.gap), contact) : contact;
  // Interacting unless r2 > reach^2 (a NaN interacts, as in the scalar loop).
  const int near_bits =
      _mm256_movemask_pd(_mm256_cmp_pd(r2, _mm256_mul_pd(reach, reach), _CMP_NGT_UQ)) & valid;
  const __m256d si = byte_mask(species_bytes(in.species, own)), sj = byte_mask(species_bytes(in.species, par));
  const __m256d cij = select(si, select(sj, c.c11, c.c10), select(sj, c.c01, c.c00));
  const int n = out.count;
  _mm256_storeu_pd(near.dx + n, pack(dx, near_bits));
  _mm256_storeu_pd(near.dy + n, pack(dy, near_bits));
  _mm256_storeu_pd(near.r2 + n, pack(r2, near_bits));
  _mm256_storeu_pd(near.contact + n, pack(contact, near_bits));
  _mm256_storeu_pd(near.cij + n, pack(cij, near_bits));
  if constexpr (kWet) _mm256_storeu_pd(near.bridged + n, pack(bridged, near_bits));
  const __m128i lanes = _mm_load_si128(reinterpret_cast<const __m128i*>(kSetLanes[near_bits]));
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out.index + n), _mm_add_epi32(_mm_set1_epi32(m), lanes));
  out.count = n + __builtin_popcount(near_bits);
  if constexpr (!kWet) return 0;
  // Bridged and beyond reach: the bridge ruptures.
  const int bridged_bits = _mm256_movemask_pd(bridged) & valid;
  ruptures += __builtin_popcount(bridged_bits & ~near_bits);
  return bridged_bits & near_bits;
}

// Second pass, four interacting pairs from packed position n (the lanes in `valid`, as a vector mask, are
// real).
template <bool kWet, bool kHertz>
inline void forces(const Constants& c, const Near& near, int n, __m256d valid, __m256d& max_overlap,
                   __m256d (&virial)[3], PairResults& out, std::int64_t& formations) {
  const __m256d dx = _mm256_loadu_pd(near.dx + n), dy = _mm256_loadu_pd(near.dy + n);
  const __m256d r = _mm256_sqrt_pd(_mm256_loadu_pd(near.r2 + n));
  const __m256d delta = _mm256_sub_pd(_mm256_loadu_pd(near.contact + n), r);
  const __m256d overlap = _mm256_cmp_pd(delta, c.zero, _CMP_GT_OQ);
  const __m256d cd = _mm256_mul_pd(_mm256_loadu_pd(near.cij + n), delta);
  __m256d f = _mm256_and_pd(overlap, kHertz ? _mm256_mul_pd(cd, _mm256_sqrt_pd(delta)) : cd);
  max_overlap = _mm256_max_pd(max_overlap, _mm256_and_pd(_mm256_and_pd(overlap, valid), delta));
  if constexpr (kWet) {
    // Touching and not bridged: a bridge forms.
    const __m256d bridged = _mm256_loadu_pd(near.bridged + n);
    const __m256d forms = _mm256_andnot_pd(bridged, _mm256_cmp_pd(delta, c.zero, _CMP_GE_OQ));
    const __m256d held = _mm256_or_pd(bridged, forms);
    f = select(held, _mm256_sub_pd(f, c.force), f);
    formations += __builtin_popcount(_mm256_movemask_pd(_mm256_and_pd(forms, valid)));
    const std::uint32_t bytes = flag_bytes(_mm256_movemask_pd(held));
    __builtin_memcpy(out.held + n, &bytes, 4);
  }
  const __m256d f_over_r = _mm256_div_pd(f, r);
  const __m256d ex = _mm256_mul_pd(f_over_r, dx), ey = _mm256_mul_pd(f_over_r, dy);
  _mm256_storeu_pd(out.ex + n, ex);
  _mm256_storeu_pd(out.ey + n, ey);
  // Lanes not in `valid` add +0, which leaves a lane as it is (a lane is never -0: it starts at +0).
  virial[0] = _mm256_add_pd(virial[0], _mm256_and_pd(valid, _mm256_mul_pd(ex, dx)));
  virial[1] = _mm256_add_pd(virial[1], _mm256_and_pd(valid, _mm256_mul_pd(ex, dy)));
  virial[2] = _mm256_add_pd(virial[2], _mm256_and_pd(valid, _mm256_mul_pd(ey, dy)));
}

template <bool kWet, bool kHertz>
void sweep(const PairSweepInput& in, int k_begin, int k_end, PairSweepSums& s) {
  const Constants c(in);
  Near near;
  PairResults out;
  __m256d max_overlap = c.zero;
  // The virial lanes 0-3 and 4-7 of summation_order.h: packed group n / 4 of a chunk goes to half (n / 4) % 2.
  __m256d low[3] = {c.zero, c.zero, c.zero}, high[3] = {c.zero, c.zero, c.zero};
  s.formations = 0;
  s.ruptures = 0;
  std::uint8_t* const flags = in.bridged;
  for (int k0 = k_begin; k0 < k_end; k0 += PairResults::kPairs) {
    const int k1 = k0 + PairResults::kPairs < k_end ? k0 + PairResults::kPairs : k_end;
    clear_pair_forces(in, k0, k1);
    out.count = 0;
    int k = k0;
    for (; k + kLanes <= k1; k += kLanes) {
      std::uint32_t bytes = 0;
      if constexpr (kWet) __builtin_memcpy(&bytes, flags + k, kLanes);
      const int kept = separations<kWet>(in, c, in.owner + k, in.partner + k, bytes, 0xf, k - k0, near, out, s.ruptures);
      if constexpr (kWet) {
        bytes = flag_bytes(kept);
        __builtin_memcpy(flags + k, &bytes, kLanes);
      }
    }
    if (k < k1) {  // the last 1-3 pairs, padded with copies of the last one
      const int n = k1 - k;
      std::int32_t own[kLanes], par[kLanes];
      std::uint32_t bytes = 0;
      for (int l = 0; l < kLanes; ++l) {
        own[l] = in.owner[k + (l < n ? l : n - 1)];
        par[l] = in.partner[k + (l < n ? l : n - 1)];
        if (kWet && l < n) bytes |= static_cast<std::uint32_t>(flags[k + l]) << (8 * l);
      }
      const int kept = separations<kWet>(in, c, own, par, bytes, (1 << n) - 1, k - k0, near, out, s.ruptures);
      if constexpr (kWet)
        for (int l = 0; l < n; ++l) flags[k + l] = static_cast<std::uint8_t>((kept >> l) & 1);
    }
    // Zeros past the last packed pair, so that the second pass's last vector reads defined numbers.
    double* const packed[] = {near.dx, near.dy, near.r2, near.contact, near.cij, near.bridged};
    for (double* a : packed) _mm256_storeu_pd(a + out.count, c.zero);
    // The forces of each group of four, and the stores of the group before it, which run while the square
    // roots and the division are under way.
    for (int n = 0; n < out.count; n += kLanes) {
      const int left = out.count - n;
      const __m256d valid = left >= kLanes ? byte_mask(0x01010101u) : byte_mask(flag_bytes((1 << left) - 1));
      forces<kWet, kHertz>(c, near, n, valid, max_overlap, (n / kLanes) % 2 ? high : low, out, s.formations);
      if (n > 0) store_pairs<kWet>(in, k0, out, n - kLanes, n);
    }
    if (out.count > 0) store_pairs<kWet>(in, k0, out, (out.count - 1) / kLanes * kLanes, out.count);
  }
  double* const lanes[] = {s.virial.wxx, s.virial.wxy, s.virial.wyy};
  for (int a = 0; a < 3; ++a) {
    _mm256_storeu_pd(lanes[a], low[a]);
    _mm256_storeu_pd(lanes[a] + kLanes, high[a]);
  }
  const __m128d half = _mm_max_pd(_mm256_castpd256_pd128(max_overlap), _mm256_extractf128_pd(max_overlap, 1));
  s.max_overlap = _mm_cvtsd_f64(_mm_max_sd(half, _mm_unpackhi_pd(half, half)));
}

}  // namespace

void pair_sweep_avx2(const PairSweepInput& in, int k_begin, int k_end, PairSweepSums& s) {
  if (in.wet) return in.hertz ? sweep<true, true>(in, k_begin, k_end, s) : sweep<true, false>(in, k_begin, k_end, s);
  return in.hertz ? sweep<false, true>(in, k_begin, k_end, s) : sweep<false, false>(in, k_begin, k_end, s);
}

}  // namespace wetgran::engine

#else  // not x86-64: never called (pair_kernel_supported is false)

namespace wetgran::engine {
void pair_sweep_avx2(const PairSweepInput&, int, int, PairSweepSums&) { __builtin_trap(); }
}  // namespace wetgran::engine

#endif
