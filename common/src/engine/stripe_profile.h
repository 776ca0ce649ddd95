// StripeProfile: one pass over the disks accumulating, per stripe of width L/10 along x, the sums that
// give the stripe's centre-of-mass velocity, densities, granular temperature and the kinetic stress
// relative to the stripe's mean velocity U (paper Eq. 5). Velocities are taken relative to the ideal
// profile first (c = v - shear_rate (x - L/2) e_y), which keeps the sums well conditioned; the kinetic
// stress relative to U then follows per stripe as sum m c c - M Cbar Cbar.
//
// Granular temperature of a stripe: T = sum m |c - Cbar|^2 / (2 N_k) (energy per degree of freedom).
#pragma once

#include <array>

#include "engine/lees_edwards_box.h"
#include "engine/particles.h"
#include "engine/state_stream.h"
#include "wetgran/run/run_result.h"
#include "wetgran/units.h"

namespace wetgran::engine {

struct StripeProfile {
  struct Sums {
    double count = 0, count_small = 0, m = 0, mcx = 0, mcy = 0, mcxcx = 0, mcxcy = 0, mcycy = 0;
    Sums& operator+=(const Sums& u) {
      count += u.count;
      count_small += u.count_small;
      m += u.m;
      mcx += u.mcx;
      mcy += u.mcy;
      mcxcx += u.mcxcx;
      mcxcy += u.mcxcy;
      mcycy += u.mcycy;
      return *this;
    }
  };
  std::array<Sums, units::kStripes> s{};

  void accumulate(const Particles& p, const LeesEdwardsBox& box) {
    reset();
    add(p, box, 0, p.size());
  }
  void reset() { s = {}; }
  // Adds the sums of disks [begin, end), summed on their own first.
  void add(const Particles& p, const LeesEdwardsBox& box, int begin, int end);
  // Adds another profile's sums, stripe by stripe (the sums of one block of a run with threads, merged in
  // block order).
  void merge(const StripeProfile& o);

  // Kinetic part of Pi (pressure-like) relative to the stripe means, times L^2.
  double kin_xx() const, kin_xy() const, kin_yy() const;
  // sum m c_x c_y relative to the ideal profile (the shear power's kinetic part), and the peculiar
  // kinetic energy relative to the ideal profile.
  double ideal_xy() const;
  double peculiar_kinetic_energy() const;
  // Profiles in lab frame.
  void fill(const LeesEdwardsBox& box, Snapshot& snap) const;
  double stripe_vy(const LeesEdwardsBox& box, int k) const;
  // Checkpoints: the sums of the last step.
  void save(StateWriter& w) const {
    for (const auto& t : s)
      for (double v : {t.count, t.count_small, t.m, t.mcx, t.mcy, t.mcxcx, t.mcxcy, t.mcycy}) w.put(v);
  }
  void restore(StateReader& r) {
    for (auto& t : s)
      for (double* v : {&t.count, &t.count_small, &t.m, &t.mcx, &t.mcy, &t.mcxcx, &t.mcxcy, &t.mcycy}) r.get(*v);
  }
};

}  // namespace wetgran::engine
