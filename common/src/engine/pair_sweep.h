// The one sweep driver of the vector kernels (pair_chunk.h), a template over the instruction set Isa
// (simd_avx2.h, simd_avx512.h) instantiated by pair_kernel_avx2.cpp and pair_kernel_avx512.cpp. It walks the
// pairs of each list block in chunks of kChunkPairs, Isa::kWidth pairs per vector, in two passes (three where
// the Isa unpacks):
//   1. for every listed pair (its ends' x, y, R and species from their records, packed_disks.h, where the
//      caller has them, else from the particle arrays) the separation, its minimum image
//      (LeesEdwardsBox::min_image with masks for its branches), R_i + R_j, C_ij and the reach test
//      (PairLaw::reaches); the interacting pairs are packed together, the bridges of the others rupture;
//   2. for the packed pairs only, the pair law (PairLaw::evaluate: the two square roots and the division, the
//      costly part), the bridge formations, the virial lanes, and each pair's force stored: pair by pair into
//      the list, or, where the Isa unpacks (AVX-512's expand), in a third pass that puts the packed forces and
//      flags back in list order a vector at a time, zeros for the pairs that do not interact.
// Each lane does the scalar loop's operations (pair_law.h), so every number is bit-identical; the virial
// lanes are those of summation_order.h (packed pair n of a chunk to lane n mod kSumLanes).
#pragma once

#include <cstdint>
#include <cstring>
#include <type_traits>

#include "engine/pair_chunk.h"
#include "engine/pair_law.h"

namespace wetgran::engine {
namespace {

template <class Isa>
struct SweepConstants {
  using V = typename Isa::V;
  V L, half_L, neg_half_L, offset, c00, c01, c10, c11, half;
  explicit SweepConstants(const PairSweepInput& in)
      : L(Isa::set1(in.L)), half_L(Isa::set1(in.half_L)), neg_half_L(Isa::set1(-in.half_L)),
        offset(Isa::set1(in.offset)), c00(Isa::set1(in.c[0][0])), c01(Isa::set1(in.c[0][1])),
        c10(Isa::set1(in.c[1][0])), c11(Isa::set1(in.c[1][1])), half(Isa::set1(0.5)) {}
};

// One chunk's interacting pairs, packed by the first pass in list order: separation, r^2, R_i + R_j, C_ij,
// whether bridged before this evaluation (all ones or 0), the list offset in the chunk; and from the second
// pass the force on the partner and (wet) the bridge flag after this evaluation. A whole vector of room past
// the last pair.
template <class Isa>
struct Chunk {
  static constexpr int kRoom = kChunkPairs + Isa::kWidth;
  int count;
  double dx[kRoom], dy[kRoom], r2[kRoom], contact[kRoom], cij[kRoom], bridged[kRoom];
  std::int32_t index[kRoom];
  double ex[kRoom], ey[kRoom];
  std::uint8_t held[kRoom];
  // Where the Isa unpacks (Isa::kUnpacks): per vector v of listed pairs, its interacting lanes and the packed
  // position of its first one.
  typename Isa::M near[kChunkPairs / Isa::kWidth + 1];
  int start[kChunkPairs / Isa::kWidth + 1];
};

// r_j - r_i to its minimum image: LeesEdwardsBox::min_image, each branch a mask.
template <class Isa>
inline void min_image(const SweepConstants<Isa>& c, typename Isa::V& dx, typename Isa::V& dy) {
  using M = typename Isa::M;
  const M right = Isa::greater(dx, c.half_L), left = Isa::less(dx, c.neg_half_L);
  // Where no lane is more than half a box away in x or y, every select below keeps its value: the vectors
  // of pairs away from the box's edges, most of them, skip the rest.
  if (Isa::count(Isa::either(Isa::either(right, left),
                             Isa::either(Isa::greater(dy, c.half_L), Isa::less(dy, c.neg_half_L)))) == 0)
    return;
  dx = Isa::select(right, Isa::sub(dx, c.L), dx);
  dy = Isa::select(right, Isa::sub(dy, c.offset), dy);
  dx = Isa::select(left, Isa::add(dx, c.L), dx);
  dy = Isa::select(left, Isa::add(dy, c.offset), dy);
  const M up1 = Isa::greater(dy, c.half_L);
  dy = Isa::select(up1, Isa::sub(dy, c.L), dy);
  const M up2 = Isa::both(up1, Isa::greater(dy, c.half_L));
  dy = Isa::select(up2, Isa::sub(dy, c.L), dy);
  const M down1 = Isa::but_not(Isa::less(dy, c.neg_half_L), up1);
  dy = Isa::select(down1, Isa::add(dy, c.L), dy);
  const M down2 = Isa::both(down1, Isa::less(dy, c.neg_half_L));
  dy = Isa::select(down2, Isa::add(dy, c.L), dy);
}

// First pass, one vector of pairs from chunk offset m (owners own[], partners par[], the lanes in `valid`
// real, `bridged` their flags before this evaluation): appends the interacting ones to ch, counts the
// ruptures, returns the flags as this pass leaves them (bridged and interacting).
template <class Isa, class Law, bool kWet, bool kPacked>
inline typename Isa::M separations(const PairSweepInput& in, const SweepConstants<Isa>& c, const Law& law,
                                   const std::int32_t* own, const std::int32_t* par, typename Isa::M bridged,
                                   typename Isa::M valid, int m, Chunk<Isa>& ch, std::int64_t& ruptures) {
  using V = typename Isa::V;
  using M = typename Isa::M;
  V dx, dy, contact;
  M si, sj;
  if constexpr (kPacked) {  // x, y, R, species from each end's record
    V o[4], q[4];
    Isa::gather_records(in.packed, own, o);
    Isa::gather_records(in.packed, par, q);
    dx = Isa::sub(q[0], o[0]);
    dy = Isa::sub(q[1], o[1]);
    contact = Isa::add(o[2], q[2]);
    si = Isa::greater(o[3], c.half);
    sj = Isa::greater(q[3], c.half);
  } else {
    dx = Isa::sub(Isa::gather(in.x, par), Isa::gather(in.x, own));
    dy = Isa::sub(Isa::gather(in.y, par), Isa::gather(in.y, own));
    contact = Isa::add(Isa::gather(in.radius, own), Isa::gather(in.radius, par));
    si = Isa::gathered_bytes(in.species, own);
    sj = Isa::gathered_bytes(in.species, par);
  }
  min_image<Isa>(c, dx, dy);
  const V r2 = Isa::add(Isa::mul(dx, dx), Isa::mul(dy, dy));
  const M near = Isa::both(valid, law.reaches(r2, contact, bridged));
  const V cij = Isa::select(si, Isa::select(sj, c.c11, c.c10), Isa::select(sj, c.c01, c.c00));
  const int n = ch.count;
  if constexpr (Isa::kUnpacks) {
    ch.near[m / Isa::kWidth] = near;
    ch.start[m / Isa::kWidth] = n;
  }
  Isa::compress_store(ch.dx + n, near, dx);
  Isa::compress_store(ch.dy + n, near, dy);
  Isa::compress_store(ch.r2 + n, near, r2);
  Isa::compress_store(ch.contact + n, near, contact);
  Isa::compress_store(ch.cij + n, near, cij);
  if constexpr (kWet) Isa::compress_store(ch.bridged + n, near, Isa::as_vector(bridged));
  if constexpr (!Isa::kUnpacks) Isa::compress_lanes(ch.index + n, near, m);
  ch.count = n + Isa::count(near);
  if constexpr (!kWet) return Isa::none();
  ruptures += Isa::count(Isa::but_not(bridged, near));  // bridged and beyond reach: the bridge ruptures
  return Isa::both(bridged, near);
}

// Second pass, one vector of packed pairs from position n (the lanes in `valid` real).
template <class Isa, class Law, bool kWet>
inline void forces(const Law& law, Chunk<Isa>& ch, int n, typename Isa::M valid, typename Isa::V& max_overlap,
                   typename Isa::V (&virial)[3], std::int64_t& formations) {
  using V = typename Isa::V;
  const V dx = Isa::load(ch.dx + n), dy = Isa::load(ch.dy + n);
  const auto e = law.evaluate(dx, dy, Isa::load(ch.r2 + n), Isa::load(ch.contact + n), Isa::load(ch.cij + n),
                              kWet ? Isa::as_mask(Isa::load(ch.bridged + n)) : Isa::none());
  max_overlap = Isa::max_where(Isa::both(e.overlap, valid), max_overlap, e.delta);
  if constexpr (kWet) {
    formations += Isa::count(Isa::both(e.forms, valid));
    Isa::store_bytes(ch.held + n, e.held);
  }
  Isa::store(ch.ex + n, e.ex);
  Isa::store(ch.ey + n, e.ey);
  virial[0] = Isa::add_where(valid, virial[0], Isa::mul(e.ex, dx));
  virial[1] = Isa::add_where(valid, virial[1], Isa::mul(e.ex, dy));
  virial[2] = Isa::add_where(valid, virial[2], Isa::mul(e.ey, dy));
}

// The forces and bridge flags of packed pairs [n_begin, n_end) of the chunk from list position k0.
template <class Isa, bool kWet>
inline void store_pairs(const PairSweepInput& in, int k0, const Chunk<Isa>& ch, int n_begin, int n_end) {
  for (int n = n_begin; n < n_end; ++n) {
    const int k = k0 + ch.index[n];
    double* f = in.pair_force + static_cast<std::size_t>(kPairForceStride) * k;
    f[0] = ch.ex[n];
    f[1] = ch.ey[n];
    if constexpr (kWet) in.bridged[k] = ch.held[n];
  }
}

template <class Isa, class Pow, bool kWet, bool kPacked>
void sweep(const PairSweepInput& in, int c_begin, int c_end, PairSums& s) {
  using V = typename Isa::V;
  using M = typename Isa::M;
  constexpr int kW = Isa::kWidth, kVectors = kSumLanes / kW;
  const SweepConstants<Isa> c(in);
  const PairLaw<Isa, Pow, kWet, true> law(in.hertz ? 1.5 : 1.0, in.rupture_gap, in.bridge_force);
  const M all = Isa::first(kW);
  Chunk<Isa> ch;
  V max_overlap = Isa::zero();
  std::int64_t formations = 0, ruptures = 0;
  std::uint8_t* const flags = in.bridged;
  for (int block = c_begin; block < c_end; ++block) {
    // The virial lanes of summation_order.h: packed vector n / kW of a chunk goes to virial[(n / kW) % kVectors].
    V virial[kVectors][3];
    for (auto& v : virial) v[0] = v[1] = v[2] = Isa::zero();
    const int k_end = in.block_start[block + 1];
    for (int k0 = in.block_start[block]; k0 < k_end; k0 += kChunkPairs) {
      const int k1 = k0 + kChunkPairs < k_end ? k0 + kChunkPairs : k_end;
      // Without unpacking, zero forces for the chunk's pairs: the pairs that do not interact keep them.
      if constexpr (!Isa::kUnpacks)
        std::memset(in.pair_force + static_cast<std::size_t>(kPairForceStride) * k0, 0,
                    sizeof(double) * kPairForceStride * static_cast<std::size_t>(k1 - k0));
      ch.count = 0;
      int k = k0;
      for (; k + kW <= k1; k += kW) {
        const M bridged = kWet ? Isa::from_bytes(flags + k) : Isa::none();
        const M kept = separations<Isa, decltype(law), kWet, kPacked>(in, c, law, in.owner + k, in.partner + k,
                                                                      bridged, all, k - k0, ch, ruptures);
        if constexpr (kWet && !Isa::kUnpacks) Isa::store_bytes(flags + k, kept);
      }
      if (k < k1) {  // the last pairs, fewer than a vector, padded with copies of the last one
        const int n = k1 - k;
        std::int32_t own[kW], par[kW];
        std::uint8_t bytes[kW] = {};
        for (int l = 0; l < kW; ++l) {
          own[l] = in.owner[k + (l < n ? l : n - 1)];
          par[l] = in.partner[k + (l < n ? l : n - 1)];
        }
        if constexpr (kWet) std::memcpy(bytes, flags + k, static_cast<std::size_t>(n));
        const M valid = Isa::first(n);
        const M bridged = kWet ? Isa::both(Isa::from_bytes(bytes), valid) : Isa::none();
        const M kept = separations<Isa, decltype(law), kWet, kPacked>(in, c, law, own, par, bridged, valid, k - k0,
                                                                      ch, ruptures);
        if constexpr (kWet && !Isa::kUnpacks) {
          Isa::store_bytes(bytes, kept);
          std::memcpy(flags + k, bytes, static_cast<std::size_t>(n));
        }
      }
      // Zeros past the last packed pair, so that the second pass's last vector reads defined numbers.
      double* const packed[] = {ch.dx, ch.dy, ch.r2, ch.contact, ch.cij, ch.bridged};
      for (double* a : packed) Isa::store(a + ch.count, Isa::zero());
      // The forces of each vector, and the stores of the vector before it, which run while the square roots
      // and the division are under way.
      for (int n = 0; n < ch.count; n += kW) {
        const M valid = ch.count - n >= kW ? all : Isa::first(ch.count - n);
        forces<Isa, decltype(law), kWet>(law, ch, n, valid, max_overlap, virial[(n / kW) % kVectors], formations);
        if constexpr (!Isa::kUnpacks)
          if (n > 0) store_pairs<Isa, kWet>(in, k0, ch, n - kW, n);
      }
      if constexpr (Isa::kUnpacks) {
        static_assert(kPairForceStride == 2, "Isa::unpack_pairs writes (e_x, e_y) per pair");
        // Every listed pair's force and flag, vector by vector: the packed values put back in list order.
        for (int v = 0, k = k0; k < k1; ++v, k += kW)
          Isa::unpack_pairs(in.pair_force + static_cast<std::size_t>(kPairForceStride) * k, kWet ? flags + k : nullptr,
                            ch.near[v], k1 - k < kW ? k1 - k : kW, ch.ex + ch.start[v], ch.ey + ch.start[v],
                            ch.held + ch.start[v]);
      } else if (ch.count > 0) {
        store_pairs<Isa, kWet>(in, k0, ch, (ch.count - 1) / kW * kW, ch.count);
      }
    }
    VirialLanes lanes;
    for (int h = 0; h < kVectors; ++h) {
      Isa::store(lanes.wxx + h * kW, virial[h][0]);
      Isa::store(lanes.wxy + h * kW, virial[h][1]);
      Isa::store(lanes.wyy + h * kW, virial[h][2]);
    }
    add_block_virial(s, lanes);
  }
  const double block_max = Isa::max_of(max_overlap);
  s.max_overlap = s.max_overlap < block_max ? block_max : s.max_overlap;
  s.formations += formations;
  s.ruptures += ruptures;
}

// The pair pass on Isa over the list blocks [c_begin, c_end) (pair_chunk.h), for the law of `in`.
template <class Isa>
void pair_sweep(const PairSweepInput& in, int c_begin, int c_end, PairSums& s) {
  const auto run = [&](auto packed) {
    constexpr bool kPacked = decltype(packed)::value;
    if (in.wet)
      return in.hertz ? sweep<Isa, HertzPow, true, kPacked>(in, c_begin, c_end, s)
                      : sweep<Isa, LinearPow, true, kPacked>(in, c_begin, c_end, s);
    return in.hertz ? sweep<Isa, HertzPow, false, kPacked>(in, c_begin, c_end, s)
                    : sweep<Isa, LinearPow, false, kPacked>(in, c_begin, c_end, s);
  };
  if (in.packed) return run(std::true_type{});
  return run(std::false_type{});
}

}  // namespace
}  // namespace wetgran::engine
