// HugePageAllocator: the allocator of the large per-disk arrays (Particles, the list's reference positions
// and pair forces). An allocation of at least kHugePageMinBytes is placed on a 2 MiB boundary, rounded up to
// whole 2 MiB pages and marked MADV_HUGEPAGE, so that where the kernel's transparent huge pages are in
// "madvise" or "always" mode (/sys/kernel/mm/transparent_hugepage/enabled) it is backed by huge pages. The
// step sweeps ~25 arrays of N doubles block by block: at 160,000 disks that is ~8,000 pages of 4 KiB, more
// than the TLB holds, against ~25 huge pages per kind of array. Smaller allocations are plain operator new
// (no rounding: a small run keeps its small footprint). Only where the bytes lie changes, never a number.
#pragma once

#include <sys/mman.h>

#include <cstddef>
#include <cstdlib>
#include <new>

namespace wetgran::engine {

inline constexpr std::size_t kHugePage = std::size_t{2} << 20;
// Arrays from 1 MiB (131,072 doubles) up; below, rounding up to a huge page would waste more than it gains.
inline constexpr std::size_t kHugePageMinBytes = std::size_t{1} << 20;

template <class T>
struct HugePageAllocator {
  // Far beyond any run (and below every size limit of the allocator functions).
  static constexpr std::size_t kMaxBytes = std::size_t{1} << 46;

  using value_type = T;
  HugePageAllocator() = default;
  template <class U>
  HugePageAllocator(const HugePageAllocator<U>&) noexcept {}

  T* allocate(std::size_t n) {
    if (n > kMaxBytes / sizeof(T)) throw std::bad_array_new_length();
    const std::size_t bytes = n * sizeof(T);
    if (bytes < kHugePageMinBytes) return static_cast<T*>(::operator new(bytes));
    const std::size_t whole = (bytes + kHugePage - 1) / kHugePage * kHugePage;
    void* p = std::aligned_alloc(kHugePage, whole);
    if (!p) throw std::bad_alloc();
    madvise(p, whole, MADV_HUGEPAGE);  // a hint: where refused, the memory is ordinary pages
    return static_cast<T*>(p);
  }
  void deallocate(T* p, std::size_t n) noexcept {
    if (n * sizeof(T) < kHugePageMinBytes) ::operator delete(p);
    else std::free(p);
  }
  template <class U>
  bool operator==(const HugePageAllocator<U>&) const noexcept {
    return true;
  }
};

}  // namespace wetgran::engine
