// Particle state in structure-of-arrays form (cache-friendly force and integrator loops).
// Positions in the primary box [0,L)^2, lab-frame velocities, forces; units in wetgran/units.h.
#pragma once

#include <cstdint>
#include <vector>

#include "engine/huge_page_allocator.h"
#include "engine/state_stream.h"

namespace wetgran::engine {

enum Species : std::uint8_t { kSmall = 0, kLarge = 1 };

// A per-disk array of doubles (huge pages for large N: huge_page_allocator.h).
using DiskArray = std::vector<double, HugePageAllocator<double>>;

struct Particles {
  DiskArray x, y, vx, vy, fx, fy;
  DiskArray radius, mass, inv_mass;
  std::vector<std::uint8_t> species;
  // Integrator-owned per-particle arrays (e.g. Gear's higher derivatives). They are permuted with the
  // rest when disks are re-sorted spatially, and are untouched by Lees-Edwards crossings.
  std::vector<DiskArray> extra;

  int size() const { return static_cast<int>(x.size()); }
  void resize(int n);
  // Reorder every per-particle array: new index k holds old particle order[k].
  void permute(const std::vector<int>& order);
  // Checkpoints: every array, in the current order. restore throws CheckpointError, before allocating
  // anything for them, when the stored arrays are not `disks` long or not `extra_arrays` integrator arrays.
  void save(StateWriter& w) const;
  void restore(StateReader& r, std::size_t disks, std::size_t extra_arrays);
};

}  // namespace wetgran::engine
