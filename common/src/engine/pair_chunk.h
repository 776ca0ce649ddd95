// The vector kernels of the pair loop's force sweep (pair_kernel.h). A kernel walks the listed pairs in
// chunks of kPairs: for each pair it computes exactly what PairForces::interact computes -- the same IEEE
// operations in the same order, with no fused multiply-add, so every number is bit-identical -- then, in
// list order as the scalar loop, adds the forces of the interacting pairs to both disks and their virial
// terms to the sums (add_pairs below), and updates the bridge flags. The largest overlap and the counts do
// not depend on order.
// The kernels are compiled for their instruction sets (per-file flags, common/CMakeLists.txt) and called
// only where the CPU has them. Their files include nothing but this header and <immintrin.h>, and what this
// header defines has internal linkage: an inline function of a shared header compiled there could be the
// copy the linker keeps for the whole binary.
#pragma once

#include <cstdint>

namespace wetgran::engine {

// What a kernel reads and writes: the particle arrays and forces, the list, the force laws' and the box's
// constants.
struct PairSweepInput {
  const double *x, *y, *radius;
  const std::uint8_t* species;            // 0 or 1 (particles.h)
  const std::int32_t *owner, *partner;    // the half list (neighbor_list.h)
  std::uint8_t* bridged;                  // wet: the bridge flags, read and updated; dry: unused
  double *fx, *fy;                        // the forces are added to these
  double c[2][2];                         // C_ij by species (hertz_repulsion.h)
  double L, half_L, offset;               // the Lees-Edwards box (lees_edwards_box.h)
  double rupture_gap, bridge_force;       // s_c and F_c (capillary_bridge.h)
  bool wet, hertz;                        // hertz: alpha = 3/2, else alpha = 1
};

// The running sums of a sweep (PairSums without the energies), continued by the kernel.
struct PairSweepSums {
  double wxx, wxy, wyy, max_overlap;
  std::int64_t formations, ruptures;
};

// The interacting pairs of one chunk from list position k0, in list order: the n-th at list offset
// index[n], with the force on the partner (ex, ey)[n], the virial terms ex dx, ex dy, ey dy, and (wet) its
// bridge flag after this evaluation.
struct PairResults {
  static constexpr int kPairs = 256;
  static constexpr int kPad = 8;  // room for a whole vector past the last pair
  int count;
  std::int32_t index[kPairs + kPad];
  double ex[kPairs + kPad], ey[kPairs + kPad], wxx[kPairs + kPad], wxy[kPairs + kPad], wyy[kPairs + kPad];
  std::uint8_t held[kPairs + kPad];
};

// The scalar loop's additions for results [n_begin, n_end) of a chunk: forces on owner and partner, virial
// sums, bridge flags.
template <bool kWet>
static inline void add_pairs(const PairSweepInput& in, int k0, const PairResults& r, int n_begin, int n_end,
                             PairSweepSums& s) {
  double wxx = s.wxx, wxy = s.wxy, wyy = s.wyy;
  for (int n = n_begin; n < n_end; ++n) {
    const int k = k0 + r.index[n];
    const int i = in.owner[k], j = in.partner[k];
    const double ex = r.ex[n], ey = r.ey[n];
    in.fx[i] -= ex;
    in.fy[i] -= ey;
    in.fx[j] += ex;
    in.fy[j] += ey;
    wxx += r.wxx[n];
    wxy += r.wxy[n];
    wyy += r.wyy[n];
    if constexpr (kWet) in.bridged[k] = r.held[n];
  }
  s.wxx = wxx;
  s.wxy = wxy;
  s.wyy = wyy;
}

// The force sweep over pairs [k_begin, k_end), continuing s.
void pair_sweep_avx2(const PairSweepInput& in, int k_begin, int k_end, PairSweepSums& s);
void pair_sweep_avx512(const PairSweepInput& in, int k_begin, int k_end, PairSweepSums& s);

}  // namespace wetgran::engine
