// BlockPartition: which disks each thread of a run owns (block_team.h, dynamics.h). With nb list blocks of
// NeighborList::kBlock disks, thread t of T owns the blocks [t nb / T, (t + 1) nb / T): the disks of those
// blocks and, the list being a half list, every pair whose owner is one of them. The pairs of thread t touch
// its own disks and partners of higher index only, up to the largest partner: touched_end, known after each
// list build.
#pragma once

#include <vector>

#include "engine/neighbor_list.h"

namespace wetgran::engine {

struct ThreadBlocks {
  int begin = 0, end = 0;  // the disks owned, [begin, end); empty when there are fewer blocks than threads
  int touched_end = 0;     // the pairs of these owners touch disks [begin, touched_end) only
};

// The partition of `disks` disks (the list's current build) among `threads` threads, in thread order.
std::vector<ThreadBlocks> partition_blocks(const NeighborList& nl, int disks, int threads);

}  // namespace wetgran::engine
