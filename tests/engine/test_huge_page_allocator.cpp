// HugePageAllocator (engine/huge_page_allocator.h): a large per-disk array starts on a 2 MiB boundary (where a
// transparent huge page can back it), a small one is an ordinary allocation, and the arrays behave as any
// vector: values, copies, growth across the threshold, and a run's bits do not depend on it.
#include <gtest/gtest.h>

#include <cstdint>

#include "engine/huge_page_allocator.h"
#include "engine/particles.h"

using wetgran::engine::DiskArray;
using wetgran::engine::kHugePage;
using wetgran::engine::kHugePageMinBytes;

namespace {
std::uintptr_t address(const DiskArray& a) { return reinterpret_cast<std::uintptr_t>(a.data()); }
constexpr std::size_t kLargeDisks = kHugePageMinBytes / sizeof(double);
}  // namespace

TEST(HugePageAllocator, LargeArraysStartOnAHugePage) {
  const DiskArray big(kLargeDisks, 1.5);
  EXPECT_EQ(address(big) % kHugePage, 0u) << "an array of " << kLargeDisks << " doubles";
  const DiskArray bigger(3 * kLargeDisks + 7, -2.0);
  EXPECT_EQ(address(bigger) % kHugePage, 0u);
  EXPECT_EQ(bigger.back(), -2.0);
}

TEST(HugePageAllocator, SmallArraysAreOrdinaryAllocations) {
  // Below the threshold nothing is rounded to 2 MiB: many small arrays do not each take a huge page.
  int aligned = 0;
  std::vector<DiskArray> small;
  for (int k = 0; k < 16; ++k) {
    small.emplace_back(kLargeDisks / 2, 1.0 * k);
    aligned += address(small.back()) % kHugePage == 0;
  }
  EXPECT_LT(aligned, 16);
  for (int k = 0; k < 16; ++k) EXPECT_EQ(small[k][kLargeDisks / 2 - 1], 1.0 * k);
}

TEST(HugePageAllocator, ArraysKeepTheirValuesAcrossTheThreshold) {
  DiskArray a;
  for (std::size_t i = 0; i < 2 * kLargeDisks; ++i) a.push_back(0.25 * static_cast<double>(i));  // grows across it
  EXPECT_EQ(address(a) % kHugePage, 0u);
  DiskArray b = a;
  ASSERT_EQ(b.size(), a.size());
  for (std::size_t i = 0; i < a.size(); i += 4099) EXPECT_EQ(b[i], 0.25 * static_cast<double>(i)) << i;
  b.resize(100);
  b.shrink_to_fit();
  EXPECT_EQ(b[99], 0.25 * 99);
}
