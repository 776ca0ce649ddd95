// BlockPartition: which disks each thread of a run owns (block_team.h, dynamics.h). With nb list blocks of
// NeighborList::kBlock disks, thread t of T owns the blocks [t nb / T, (t + 1) nb / T): the disks of those
// blocks and, the list being a half list, every pair whose owner is one of them.
#pragma once

#include <vector>

#include "engine/neighbor_list.h"

namespace wetgran::engine {

struct ThreadBlocks {
  int begin = 0, end = 0;  // the disks owned, [begin, end); empty when there are fewer blocks than threads
};

// The partition of `disks` disks among `threads` threads, in thread order.
std::vector<ThreadBlocks> partition_blocks(int disks, int threads);

}  // namespace wetgran::engine
