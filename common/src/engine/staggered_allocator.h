// StaggeredAllocator: per-disk arrays start at different offsets modulo 4 KiB.
//
// Why: large std::vector buffers come from mmap, page-aligned plus the same 16-byte header, so element
// i of every per-disk array lands in the same L1 set (32 KiB, 8-way: addresses 4 KiB apart share a
// set). The corrector streams 15 arrays at once and the pair loop a dozen: beyond 8 ways they evict
// each other on every line. At L = 200 that doubled the L1 misses of the corrector and the pair loop
// (callgrind) and made a particle-step ~40 % dearer than at L = 20, where the arrays are small heap
// blocks at scattered offsets. Successive buffers here start 128 B further on (31 slots in 4 KiB),
// 64-byte aligned. The offsets touch no numbers: results do not depend on them.
#pragma once

#include <atomic>
#include <cstddef>
#include <new>
#include <vector>

namespace wetgran::engine {

template <class T>
struct StaggeredAllocator {
  using value_type = T;
  StaggeredAllocator() = default;
  template <class U>
  StaggeredAllocator(const StaggeredAllocator<U>&) {}

  T* allocate(std::size_t n) {
    static std::atomic<unsigned> next_slot{0};
    constexpr std::size_t kPage = 4096, kStep = 128, kSlots = 31, kHeader = 64;
    const std::size_t offset = kHeader + kStep * (next_slot.fetch_add(1, std::memory_order_relaxed) % kSlots);
    char* raw = static_cast<char*>(::operator new(n * sizeof(T) + offset, std::align_val_t{kPage}));
    char* data = raw + offset;
    reinterpret_cast<char**>(data)[-1] = raw;  // the header keeps the block's start for deallocate
    return reinterpret_cast<T*>(data);
  }
  void deallocate(T* p, std::size_t) noexcept {
    ::operator delete(reinterpret_cast<char**>(p)[-1], std::align_val_t{4096});
  }
  template <class U>
  bool operator==(const StaggeredAllocator<U>&) const {
    return true;
  }
};

// A per-disk array.
template <class T>
using DiskArray = std::vector<T, StaggeredAllocator<T>>;

}  // namespace wetgran::engine
