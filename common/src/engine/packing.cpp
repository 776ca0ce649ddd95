#include "engine/packing.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "engine/lees_edwards_box.h"
#include "engine/neighbor_list.h"
#include "engine/pair_forces.h"
#include "wetgran/units.h"

namespace wetgran::engine {

int disk_count(double phi, double L) {
  return 2 * static_cast<int>(std::lround(phi * L * L / (2.0 * units::kMeanDiskArea)));
}

namespace {

// FIRE's parameters (Bitzek et al. 2006) in the relaxation units of k = 1 and unit masses.
constexpr double kForceTol = 1e-7, kDt0 = 0.05, kDtMax = 0.5, kFinc = 1.1, kFdec = 0.5, kAlpha0 = 0.1,
                 kFalpha = 0.99;
constexpr int kNmin = 5, kMaxIter = 200000;

// Half small, half large disks (the large ones last) at uniform random positions in the box.
void place_disks(Particles& p, int n, double L, Random& rng) {
  for (int i = 0; i < n; ++i) {
    const bool large = i >= n / 2;
    p.species[i] = large ? kLarge : kSmall;
    p.radius[i] = large ? units::kRadiusLarge : units::kRadiusSmall;
    p.mass[i] = units::kPi * units::kDensity * p.radius[i] * p.radius[i];
    p.inv_mass[i] = 1.0 / p.mass[i];
    p.x[i] = rng.uniform() * L;
    p.y[i] = rng.uniform() * L;
  }
}

// The sums FIRE steers by: the largest |F|^2, the power F.v, sum |v|^2 and sum |F|^2.
struct FireSums {
  double fmax2 = 0, power = 0, v2 = 0, f2 = 0;
};

FireSums fire_sums(const Particles& p, int n) {
  FireSums s;
  for (int i = 0; i < n; ++i) {
    const double ff = p.fx[i] * p.fx[i] + p.fy[i] * p.fy[i];
    s.fmax2 = std::max(s.fmax2, ff);
    s.f2 += ff;
    s.v2 += p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i];
    s.power += p.fx[i] * p.vx[i] + p.fy[i] * p.vy[i];
  }
  return s;
}

// FIRE's time step and mixing, adapted at each step.
struct FireState {
  double dt = kDt0, a = kAlpha0;
  int since_negative = 0;
};

// Downhill (power > 0): the velocities turn towards the forces, and after kNmin such steps dt grows and the
// mixing a shrinks; uphill: the velocities stop, dt shrinks and a is reset.
void fire_mix(Particles& p, int n, const FireSums& s, FireState& f) {
  if (s.power > 0) {
    const double scale = s.f2 > 0 ? f.a * std::sqrt(s.v2 / s.f2) : 0.0;
    for (int i = 0; i < n; ++i) {
      p.vx[i] = (1 - f.a) * p.vx[i] + scale * p.fx[i];
      p.vy[i] = (1 - f.a) * p.vy[i] + scale * p.fy[i];
    }
    if (++f.since_negative > kNmin) {
      f.dt = std::min(f.dt * kFinc, kDtMax);
      f.a *= kFalpha;
    }
  } else {
    f.since_negative = 0;
    f.dt *= kFdec;
    f.a = kAlpha0;
    std::fill(p.vx.begin(), p.vx.end(), 0.0);
    std::fill(p.vy.begin(), p.vy.end(), 0.0);
  }
}

// Semi-implicit Euler, the usual FIRE MD step.
void fire_md_step(Particles& p, int n, double dt, const LeesEdwardsBox& box) {
  for (int i = 0; i < n; ++i) {
    p.vx[i] += dt * p.fx[i];
    p.vy[i] += dt * p.fy[i];
    double vy = p.vy[i];
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * vy;
    box.wrap(p.x[i], p.y[i], vy);
  }
}

}  // namespace

PackingReport pack_disks(Particles& p, double L, double phi, Random& rng, const std::atomic<bool>* stop) {
  PackingReport rep;
  const int n = disk_count(phi, L);
  p.resize(n);
  place_disks(p, n, L, rng);
  rep.N = n;
  double area = 0;
  for (int i = 0; i < n; ++i) area += units::kPi * p.radius[i] * p.radius[i];
  rep.phi_actual = area / (L * L);

  // FIRE on U = sum k delta^2 / 2 with unit masses; k = 1 sets the relaxation units.
  const LeesEdwardsBox box(L, 0.0);
  NeighborList nl(0.0, 0.3, units::kRadiusLarge);
  const PairForces harmonic(HertzRepulsion(1.0, 1.0, 1.0, 1.0), CapillaryBridge{}, false);
  FireState fire;
  p.vx.assign(n, 0.0);
  p.vy.assign(n, 0.0);
  // FIRE's steps are bounded (kDtMax, forces of order 1), so a disk that leaves the box means a bug, not a
  // parameter: it is reported, never indexed.
  auto left_box = [&] {
    rep.failure = "initial packing: disk " + std::to_string(nl.bad_disk()) + " left the box during the relaxation";
    return rep;
  };
  if (!nl.build(p, box, 0.0, true)) return left_box();
  PairSums sums = harmonic.compute(p, box, nl, false);
  int it = 0;
  for (; it < kMaxIter; ++it) {
    if (stop && stop->load(std::memory_order_relaxed)) {
      rep.cancelled = true;
      break;
    }
    const FireSums s = fire_sums(p, n);
    if (s.fmax2 < kForceTol * kForceTol) {
      rep.converged = true;
      break;
    }
    fire_mix(p, n, s, fire);
    fire_md_step(p, n, fire.dt, box);
    if (nl.needs_rebuild(p, box, 0.0) && !nl.build(p, box, 0.0, false)) return left_box();
    sums = harmonic.compute(p, box, nl, false);
  }
  rep.iterations = it;
  rep.max_overlap = sums.max_overlap;
  p.vx.assign(n, 0.0);
  p.vy.assign(n, 0.0);
  return rep;
}

}  // namespace wetgran::engine
