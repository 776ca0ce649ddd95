#include "engine/block_partition.h"

#include <algorithm>
#include <cstdint>
#include <vector>

namespace wetgran::engine {

std::vector<ThreadBlocks> partition_blocks(int disks, int threads) {
  constexpr int kBlock = NeighborList::kBlock;
  const std::int64_t nb = (disks + kBlock - 1) / kBlock;
  std::vector<ThreadBlocks> part(threads);
  for (int t = 0; t < threads; ++t) {
    ThreadBlocks& w = part[t];
    w.begin = static_cast<int>(std::min<std::int64_t>(disks, t * nb / threads * kBlock));
    w.end = static_cast<int>(std::min<std::int64_t>(disks, (t + 1) * nb / threads * kBlock));
  }
  return part;
}

}  // namespace wetgran::engine
