// The vector half of the pair loop's force sweep (pair_kernel.h): a kernel takes a chunk of up to kPairs
// consecutive listed pairs and computes, for each, exactly what PairForces::interact computes -- the same
// IEEE operations in the same order, with no fused multiply-add, so every number is bit-identical -- and
// updates the bridge flags. It leaves the rest to the scalar pass in PairForces, which walks the
// interacting pairs in list order and adds their forces and virial terms, so that every sum is taken in
// the scalar loop's order.
// The kernels are compiled for their instruction sets (per-file flags, common/CMakeLists.txt) and called
// only where the CPU has them. Their files include nothing but this header and <immintrin.h>: an inline
// function of a shared header compiled there could be the copy the linker keeps for the whole binary.
#pragma once

#include <cstdint>

namespace wetgran::engine {

// What a kernel reads: the particle arrays, the list, the force laws' and the box's constants.
struct PairChunkInput {
  const double *x, *y, *radius;
  const std::uint8_t* species;            // 0 or 1 (particles.h)
  const std::int32_t *owner, *partner;    // the half list (neighbor_list.h)
  std::uint8_t* bridged;                  // wet: the bridge flags, read and updated; dry: unused
  double c[2][2];                         // C_ij by species (hertz_repulsion.h)
  double L, half_L, offset;               // the Lees-Edwards box (lees_edwards_box.h)
  double rupture_gap, bridge_force;       // s_c and F_c (capillary_bridge.h)
  bool wet, hertz;                        // hertz: alpha = 3/2, else alpha = 1
};

// What a kernel gives back for pairs [k_begin, k_end): the interacting ones (offsets m = k - k_begin,
// ascending), and for each m the force on the partner (ex, ey) and the virial terms ex dx, ex dy, ey dy;
// the largest overlap (0 if none) and the bridges formed and ruptured.
struct PairChunk {
  static constexpr int kPairs = 256;
  static constexpr int kPad = 8;  // room for a whole vector past the last pair
  int count;
  std::int32_t index[kPairs + kPad];
  double ex[kPairs + kPad], ey[kPairs + kPad], wxx[kPairs + kPad], wxy[kPairs + kPad], wyy[kPairs + kPad];
  double max_overlap;
  std::int64_t formations, ruptures;
};

// k_end - k_begin in [1, kPairs].
void pair_chunk_avx2(const PairChunkInput& in, int k_begin, int k_end, PairChunk& out);
void pair_chunk_avx512(const PairChunkInput& in, int k_begin, int k_end, PairChunk& out);

}  // namespace wetgran::engine
