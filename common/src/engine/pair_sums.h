// The sums of a force evaluation over pairs: one struct for the scalar loop, the vector kernels, the list
// blocks and the threads, added up in the order of summation_order.h. Included by the kernel files: what it
// defines has internal linkage, and a kernel file never constructs one (its constructor is inline).
#pragma once

#include <cstdint>

#include "engine/summation_order.h"

namespace wetgran::engine {

struct PairSums {
  double wxx = 0, wxy = 0, wyy = 0;  // contact virial sum_{i<j} r_ij,a F_ij,b (wyx = wxy: central forces)
  double max_overlap = 0;            // largest delta seen
  double elastic = 0, capillary = 0; // energies (only when requested)
  std::int64_t formations = 0, ruptures = 0;
};

// One list block's virial lanes, reduced by the fixed tree, added to s.
static inline void add_block_virial(PairSums& s, const VirialLanes& v) {
  s.wxx += reduce_lanes(v.wxx);
  s.wxy += reduce_lanes(v.wxy);
  s.wyy += reduce_lanes(v.wyy);
}

// The sums of a later list block (or run of blocks) added to s: the block order of summation_order.h.
static inline void add_sums(PairSums& s, const PairSums& later) {
  s.wxx += later.wxx;
  s.wxy += later.wxy;
  s.wyy += later.wyy;
  s.max_overlap = s.max_overlap < later.max_overlap ? later.max_overlap : s.max_overlap;
  s.elastic += later.elastic;
  s.capillary += later.capillary;
  s.formations += later.formations;
  s.ruptures += later.ruptures;
}

}  // namespace wetgran::engine
