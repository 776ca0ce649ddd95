// The vector kernels of the pair loop's force sweep (pair_kernel.h). A kernel walks the pairs of one list
// block in chunks of kChunkPairs: for each pair it computes exactly what PairForces::interact computes --
// the same IEEE operations in the same order, with no fused multiply-add, so every number is bit-identical
// -- then stores the forces of the interacting pairs (store_pairs below, zeros for the others), updates the
// bridge flags and adds the virial terms to the lanes of the summation order (summation_order.h).
// The kernels are compiled for their instruction sets (per-file flags, common/CMakeLists.txt) and called
// only where the CPU has them. Their files include nothing but this header and <immintrin.h>, and what this
// header defines has internal linkage: an inline function of a shared header compiled there could be the
// copy the linker keeps for the whole binary.
#pragma once

#include <cstdint>
#include <cstring>

#include "engine/summation_order.h"

namespace wetgran::engine {

// What a kernel reads and writes: the particle arrays and forces, the list, the force laws' and the box's
// constants.
struct PairSweepInput {
  const double *x, *y, *radius;
  const std::uint8_t* species;            // 0 or 1 (particles.h)
  const std::int32_t *owner, *partner;    // the half list (neighbor_list.h)
  std::uint8_t* bridged;                  // wet: the bridge flags, read and updated; dry: unused
  double* pair_force;                     // the pairs' forces are stored here (summation_order.h)
  double c[2][2];                         // C_ij by species (hertz_repulsion.h)
  double L, half_L, offset;               // the Lees-Edwards box (lees_edwards_box.h)
  double rupture_gap, bridge_force;       // s_c and F_c (capillary_bridge.h)
  bool wet, hertz;                        // hertz: alpha = 3/2, else alpha = 1
};

// The sums of one block's sweep: the virial lanes (summation_order.h), the largest overlap, the counts.
struct PairSweepSums {
  VirialLanes virial;
  double max_overlap;
  std::int64_t formations, ruptures;
};

// The interacting pairs of one chunk from list position k0, in list order: the n-th at list offset
// index[n], with the force on the partner (ex, ey)[n] and (wet) its bridge flag after this evaluation.
struct PairResults {
  static constexpr int kPairs = kChunkPairs;
  static constexpr int kPad = 8;  // room for a whole vector past the last pair
  int count;
  std::int32_t index[kPairs + kPad];
  double ex[kPairs + kPad], ey[kPairs + kPad];
  std::uint8_t held[kPairs + kPad];
};

// Zero forces for the chunk's pairs [k0, k1): the pairs that do not interact keep them.
static inline void clear_pair_forces(const PairSweepInput& in, int k0, int k1) {
  std::memset(in.pair_force + static_cast<std::size_t>(kPairForceStride) * k0, 0,
              sizeof(double) * kPairForceStride * static_cast<std::size_t>(k1 - k0));
}

// The forces and bridge flags of results [n_begin, n_end) of a chunk.
template <bool kWet>
static inline void store_pairs(const PairSweepInput& in, int k0, const PairResults& r, int n_begin, int n_end) {
  for (int n = n_begin; n < n_end; ++n) {
    const int k = k0 + r.index[n];
    double* f = in.pair_force + static_cast<std::size_t>(kPairForceStride) * k;
    f[0] = r.ex[n];
    f[1] = r.ey[n];
    if constexpr (kWet) in.bridged[k] = r.held[n];
  }
}

// The force sweep over the pairs [k_begin, k_end) of one list block; sets s.
void pair_sweep_avx2(const PairSweepInput& in, int k_begin, int k_end, PairSweepSums& s);
void pair_sweep_avx512(const PairSweepInput& in, int k_begin, int k_end, PairSweepSums& s);

}  // namespace wetgran::engine
