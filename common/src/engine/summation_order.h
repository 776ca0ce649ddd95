// The summation order of the force evaluation, defined once for the scalar loop and every vector kernel, so
// that each gives the same bits (docs/engine.md, Determinism). It is chosen so that wide vector code follows it at
// full speed, and so that no sum depends on how the list blocks are shared among threads.
//
// - Pair forces. Each listed pair k stores its force of this evaluation in pair_force[2k, 2k + 2):
//   e = (e_x, e_y), the force on the partner (zero when the pair does not interact). The force
//   on disk i is then the sum, in ascending list position, of its own terms: 0 + t_1 + t_2 + ..., with
//   t = e where i is the partner and -e where it is the owner (NeighborList::incidence). A disk's sum reads
//   its pairs' terms only, whichever thread wrote them. For a disk this is the order in which adding each
//   pair's force to both disks in list order adds them.
// - Virial. Within a list block, the pairs are taken in chunks of kChunkPairs list positions from the
//   block's first pair; the interacting pairs of a chunk, in list order, are numbered n = 0, 1, ... and
//   pair n's terms (e_x dx, e_x dy, e_y dy) are added to lane n mod kSumLanes. The lanes start at zero at
//   the block's first pair and run through its chunks; at the block's end they are reduced by the fixed
//   tree of reduce_lanes, and the block's sums are added to the running sums block after block, in block
//   order.
// - The largest overlap and the formation and rupture counts do not depend on the order.
// - Sums over the disks (the cosine field's mean, cosine_field.cpp): disk i is added to lane i mod kSumLanes,
//   the lanes are reduced by reduce_lanes.
//
// Kernel files include this header (through pair_chunk.h): what it defines has internal linkage.
#pragma once

namespace wetgran::engine {

// Lanes of the virial sums: one AVX-512 vector of doubles, two AVX2 vectors.
inline constexpr int kSumLanes = 8;
// List positions per chunk of the virial numbering (and of the kernels' passes).
inline constexpr int kChunkPairs = 256;
// Doubles per pair in pair_force: (e_x, e_y).
inline constexpr int kPairForceStride = 2;

// The virial sums of one block, lane by lane.
struct VirialLanes {
  double wxx[kSumLanes], wxy[kSumLanes], wyy[kSumLanes];
};

static inline void clear_lanes(VirialLanes& v) {
  for (int l = 0; l < kSumLanes; ++l) v.wxx[l] = v.wxy[l] = v.wyy[l] = 0.0;
}

// ((l0 + l4) + (l2 + l6)) + ((l1 + l5) + (l3 + l7)): the order of a 512-bit vector halved twice.
static inline double reduce_lanes(const double* l) {
  return ((l[0] + l[4]) + (l[2] + l[6])) + ((l[1] + l[5]) + (l[3] + l[7]));
}

}  // namespace wetgran::engine
