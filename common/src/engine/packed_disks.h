// PackedDisks: what the pair pass reads of each disk, in one 32-byte record per disk: (x, y, R, species as 0.0
// or 1.0). A vector kernel loads a pair's end with one 32-byte load and transposes the records of a vector of
// pairs into vectors of x, y, R and species (pair_sweep.h), instead of four scalar loads from four arrays per
// end; records are 64-byte aligned, so a record never straddles two cache lines. Copies of Particles' values,
// not a second state: Dynamics packs a block's positions where they change (the prediction and wrap) and
// whole records after a list build (which re-sorts the disks) and after a restore; what it packs is what the
// particle arrays hold, so a kernel reading the records gives the bits of one reading the arrays.
#pragma once

#include <cstddef>

#include "engine/pair_chunk.h"
#include "engine/particles.h"

namespace wetgran::engine {

class PackedDisks {
 public:
  static constexpr int kFields = kRecordDoubles;  // x, y, R, species

  int disks() const { return disks_; }
  // Room for n disks' records (their values undefined until packed); n = 0 frees them.
  void resize(int n);
  // Records [begin, end) from p (begin, end within disks()).
  void pack(const Particles& p, int begin, int end);
  // Their positions only, where R and species are packed already and have not moved (no re-sort since).
  void pack_positions(const Particles& p, int begin, int end);
  // Disk i's record at data() + kFields i.
  const double* data() const { return base_; }

 private:
  DiskArray buffer_;
  double* base_ = nullptr;
  int disks_ = 0;
};

}  // namespace wetgran::engine
