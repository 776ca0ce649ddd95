// Hand-made configurations for engine tests: a few disks at chosen positions and velocities, run by the
// engine's own Dynamics (no protocol, no packing), with the energy bookkeeping done here in the test.
#pragma once

#include <memory>
#include <string>

#include "engine/dynamics.h"
#include "engine/packing.h"
#include "engine/pair_forces.h"
#include "engine/particles.h"
#include "engine/random.h"
#include "wetgran/units.h"

namespace wetgran::testing {

struct Disk {
  double x, y, vx, vy;
  bool large;
};

inline engine::Particles make_disks(const std::vector<Disk>& disks) {
  engine::Particles p;
  p.resize(static_cast<int>(disks.size()));
  for (std::size_t i = 0; i < disks.size(); ++i) {
    const auto& d = disks[i];
    p.x[i] = d.x;
    p.y[i] = d.y;
    p.vx[i] = d.vx;
    p.vy[i] = d.vy;
    p.species[i] = d.large ? engine::kLarge : engine::kSmall;
    p.radius[i] = d.large ? units::kRadiusLarge : units::kRadiusSmall;
    p.mass[i] = units::kPi * p.radius[i] * p.radius[i];
    p.inv_mass[i] = 1.0 / p.mass[i];
  }
  return p;
}

// A random packing at phi in an L x L box from `seed`, moving with the ideal shear profile plus a little
// thermal noise in x (0.05), as a sheared system starts.
inline engine::Particles sheared_packing(double L, double phi, double shear_rate, std::uint64_t seed) {
  engine::Particles p;
  engine::Random rng(seed);
  engine::pack_disks(p, L, phi, rng);
  for (int i = 0; i < p.size(); ++i) {
    p.vx[i] = 0.05 * rng.normal();
    p.vy[i] = shear_rate * (p.x[i] - L / 2);
  }
  return p;
}

// A small world: box, list, force laws and the Dynamics that steps them.
struct World {
  engine::LeesEdwardsBox box;
  engine::NeighborList nl;
  engine::PairForces forces;
  engine::Dynamics dyn;
  engine::Particles p;
  std::int64_t n = 0, ruptures = 0, formations = 0;

  World(engine::Particles particles, double L, double shear_rate, double eps, double dt,
        const std::string& integrator = "gear5", double C = 1e4, double alpha = 1.5)
      : box(L, shear_rate),
        nl(eps, 0.3, units::kRadiusLarge),
        forces(engine::HertzRepulsion(C, alpha, units::kRadiusSmall, units::kRadiusLarge),
               engine::CapillaryBridge{1.0, eps}, eps > 0),
        dyn(box, nl, forces, engine::make_integrator(integrator), dt),
        p(std::move(particles)) {
    dyn.set_resort(false);  // the tests follow disks by index
    dyn.start(p);
  }
  void run(std::int64_t steps) {
    for (std::int64_t k = 0; k < steps; ++k) {
      const auto rep = dyn.step(p, ++n);
      ruptures += rep.sums.ruptures;
      formations += rep.sums.formations;
    }
  }
  double kinetic() const {
    double e = 0;
    for (int i = 0; i < p.size(); ++i) e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
    return e;
  }
  double potential() const {
    const auto e = forces.energy_only(p, box, nl);
    return e.elastic + e.capillary;
  }
};

}  // namespace wetgran::testing
