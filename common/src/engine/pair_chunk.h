// The vector kernels of the pair pass (pair_kernel.h): what PairForces hands them, and their entry points.
// A kernel walks the pairs of its list blocks in chunks of kChunkPairs (pair_sweep.h, the one driver of
// every kernel) and computes for each pair exactly what the scalar loop computes (pair_law.h).
// The kernels are compiled for their instruction sets (per-file flags, common/CMakeLists.txt) and called only
// where the CPU has them. Their files include nothing but the engine's kernel headers (this one, pair_sums.h,
// summation_order.h, pair_law.h, pair_sweep.h, their simd_*.h) and <immintrin.h>, and what those headers
// define has internal linkage: an inline function of a shared header compiled there could be the copy the
// linker keeps for the whole binary.
#pragma once

#include <cstdint>

#include "engine/pair_sums.h"

namespace wetgran::engine {

// Doubles per disk in the records of PairSweepInput::packed: x, y, R, species (packed_disks.h).
inline constexpr int kRecordDoubles = 4;

// What a kernel reads and writes: the particle arrays, the list with its blocks, the force laws' and the
// box's constants.
struct PairSweepInput {
  const double *x, *y, *radius;
  const std::uint8_t* species;            // 0 or 1 (particles.h)
  const double* packed;                   // the same disks' records (packed_disks.h), or null: read the arrays
  const std::int32_t *owner, *partner;    // the half list (neighbor_list.h)
  const std::int32_t* block_start;        // block c's pairs are [block_start[c], block_start[c + 1])
  std::uint8_t* bridged;                  // wet: the bridge flags, read and updated; dry: unused
  double* pair_force;                     // the pairs' forces are stored here (summation_order.h)
  double c[2][2];                         // C_ij by species (hertz_repulsion.h)
  double L, half_L, offset;               // the Lees-Edwards box (lees_edwards_box.h)
  double rupture_gap, bridge_force;       // s_c and F_c (capillary_bridge.h)
  bool wet, hertz;                        // hertz: alpha = 3/2, else alpha = 1
};

// The pair pass over the list blocks [c_begin, c_end): the pairs' forces and bridge flags stored, the sums
// added to s block after block (summation_order.h).
void pair_sweep_avx2(const PairSweepInput& in, int c_begin, int c_end, PairSums& s);
void pair_sweep_avx512(const PairSweepInput& in, int c_begin, int c_end, PairSums& s);

}  // namespace wetgran::engine
