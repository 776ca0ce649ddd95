// Initial packing: N = 2 round(phi L^2 / (2 a)) disks, half small and half large, placed uniformly at
// random and relaxed by FIRE (Bitzek et al., PRL 97, 170201) on a harmonic repulsion until the largest
// net force is below a tolerance. Below jamming (phi < ~0.84) that removes overlaps to numerical noise;
// above it (phi = 0.86) the minimum is a jammed packing whose overlaps are physical, of order
// (phi - phi_J) D, and the run starts from that force-balanced state.
#pragma once

#include <atomic>
#include <cstdint>
#include <string>

#include "engine/particles.h"
#include "engine/random.h"

namespace wetgran::engine {

struct PackingReport {
  int N = 0;
  double phi_actual = 0;
  int iterations = 0;
  double max_overlap = 0;  // in D, after relaxation
  bool converged = false;
  bool cancelled = false;  // the stop flag was set: p is not a packing
  std::string failure;     // non-empty: the relaxation broke down (a disk left the box); p is not a packing
};

// N = 2 round(phi L^2 / (2 a)), a the mean disk area (units::kMeanDiskArea).
int disk_count(double phi, double L);
// Fills radius, mass, species, x, y; velocities zero. Deterministic in rng. Checks `stop` (may be null)
// at every relaxation step and returns early, with cancelled set, when it is true.
PackingReport pack_disks(Particles& p, double L, double phi, Random& rng, const std::atomic<bool>* stop = nullptr);

}  // namespace wetgran::engine
