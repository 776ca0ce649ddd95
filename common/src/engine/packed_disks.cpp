#include "engine/packed_disks.h"

#include <cstdint>

namespace wetgran::engine {

namespace {
constexpr std::size_t kAlignDoubles = 64 / sizeof(double);
}

void PackedDisks::resize(int n) {
  disks_ = n;
  if (n == 0) {
    buffer_ = DiskArray();
    base_ = nullptr;
    return;
  }
  buffer_.assign(static_cast<std::size_t>(kFields) * n + kAlignDoubles, 0.0);
  const auto address = reinterpret_cast<std::uintptr_t>(buffer_.data());
  const std::size_t misalign = address % 64 / sizeof(double);
  base_ = buffer_.data() + (misalign == 0 ? 0 : kAlignDoubles - misalign);
}

void PackedDisks::pack(const Particles& p, int begin, int end) {
  const double *x = p.x.data(), *y = p.y.data(), *r = p.radius.data();
  const std::uint8_t* s = p.species.data();
  double* rec = base_ + static_cast<std::size_t>(kFields) * begin;
  for (int i = begin; i < end; ++i, rec += kFields) {
    rec[0] = x[i];
    rec[1] = y[i];
    rec[2] = r[i];
    rec[3] = s[i] != 0 ? 1.0 : 0.0;  // as the kernels read a species byte: 0 or not
  }
}

void PackedDisks::pack_positions(const Particles& p, int begin, int end) {
  const double *x = p.x.data(), *y = p.y.data();
  double* rec = base_ + static_cast<std::size_t>(kFields) * begin;
  for (int i = begin; i < end; ++i, rec += kFields) {
    rec[0] = x[i];
    rec[1] = y[i];
  }
}

}  // namespace wetgran::engine
