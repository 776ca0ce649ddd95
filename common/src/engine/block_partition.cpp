#include "engine/block_partition.h"

#include <algorithm>
#include <cstdint>

namespace wetgran::engine {

std::vector<ThreadBlocks> partition_blocks(const NeighborList& nl, int disks, int threads) {
  constexpr int kBlock = NeighborList::kBlock;
  const std::int64_t nb = (disks + kBlock - 1) / kBlock;
  std::vector<ThreadBlocks> part(threads);
  for (int t = 0; t < threads; ++t) {
    ThreadBlocks& w = part[t];
    w.begin = static_cast<int>(std::min<std::int64_t>(disks, t * nb / threads * kBlock));
    w.end = static_cast<int>(std::min<std::int64_t>(disks, (t + 1) * nb / threads * kBlock));
    w.touched_end = w.end;
    if (w.begin == w.end) continue;
    for (int k = nl.pairs_begin(w.begin), k_end = nl.pairs_end(w.end); k < k_end; ++k)
      w.touched_end = std::max(w.touched_end, nl.partner[k] + 1);
  }
  return part;
}

}  // namespace wetgran::engine
