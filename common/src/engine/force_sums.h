// The force sums of the vector kernels (pair_chunk.h), a template over the instruction set Isa (simd_avx2.h,
// simd_avx512.h): each disk's force is the sum of its terms in ascending list position (summation_order.h).
// The disks of a group have the same number of terms (NeighborList::incidence), so Isa::kWidth disks of a
// group are summed at once, disk l in lane l, term after term: term m of every lane is gathered (its index,
// then the pair's force by it), its sign (-1 for the owner's term, +1 for the partner's) applied by a
// multiplication as in the scalar loop, and added to the lane. Each disk's sum is the scalar loop's, operation
// for operation, so the bits are the same.
#pragma once

#include <cstdint>

#include "engine/pair_chunk.h"

namespace wetgran::engine {
namespace {

template <class Isa>
void force_sums(const ForceSumInput& in, double* fx, double* fy) {
  using V = typename Isa::V;
  constexpr int kW = Isa::kWidth;
  const V plus = Isa::set1(1.0), minus = Isa::set1(-1.0);
  const std::int32_t* term = in.term;
  const std::int32_t* disk = in.disk;
  for (int g = 0; g < in.groups; ++g) {
    const int width = in.group_width[g], disks = in.group_disks[g];
    for (int d = 0; d < disks; d += kW) {
      const int n = disks - d < kW ? disks - d : kW;  // the last vector of a group: its last disk repeated
      std::int32_t first_term[kW];
      for (int l = 0; l < kW; ++l) first_term[l] = (l < n ? l : n - 1) * width;
      V sx = Isa::zero(), sy = Isa::zero();
      for (int m = 0; m < width; ++m) {
        std::int32_t at[kW];  // term 2k or 2k + 1: pair k's force at pair_force[2k]
        int odd = 0;
        for (int l = 0; l < kW; ++l) {
          const std::int32_t t = term[first_term[l] + m];
          at[l] = t & ~1;
          odd |= (t & 1) << l;
        }
        const V sign = Isa::select(Isa::from_bits(odd), minus, plus);
        sx = Isa::add(sx, Isa::mul(sign, Isa::gather(in.pair_force, at)));
        sy = Isa::add(sy, Isa::mul(sign, Isa::gather(in.pair_force + 1, at)));
      }
      alignas(64) double tx[kW], ty[kW];
      Isa::store(tx, sx);
      Isa::store(ty, sy);
      for (int l = 0; l < n; ++l) {
        fx[disk[l]] = tx[l];
        fy[disk[l]] = ty[l];
      }
      term += n * width;
      disk += n;
    }
  }
}

}  // namespace
}  // namespace wetgran::engine
