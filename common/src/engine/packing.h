// Initial packing: N = 2 round(phi L^2 / (2 a)) disks, half small and half large, placed uniformly at
// random and relaxed by FIRE (Bitzek et al., PRL 97, 170201) on a harmonic repulsion until the largest
// net force is below a tolerance. Below jamming (phi < ~0.84) that removes overlaps to numerical noise;
// above it (phi = 0.86) the minimum is a jammed packing whose overlaps are physical, of order
// (phi - phi_J) D, and the run starts from that force-balanced state.
#pragma once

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
};

int disk_count(double phi, double L);
// Fills radius, mass, species, x, y; velocities zero. Deterministic in rng.
PackingReport pack_disks(Particles& p, double L, double phi, Random& rng);

}  // namespace wetgran::engine
