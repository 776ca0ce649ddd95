// EnergyLedger: E = peculiar kinetic (relative to the ideal profile) + elastic + capillary, the work
// done by the drive W = integral of its power dt (trapezoidal in time), and the energy removed by
// ruptures (eps each). The power is the shear's sigma_xy^ideal shear_rate L^2, or in the cosine protocol
// the field's sum_i F_i' v_y,i (cosine_field.h; the ideal profile is then zero and E's kinetic part the
// full one). For lab-frame Lees-Edwards dynamics d(E)/dt = sigma_xy^ideal shear_rate L^2 exactly, where
// sigma^ideal takes the kinetic part relative to the ideal profile, and in the periodic box of the
// cosine protocol d(E)/dt = sum_i F_i' v_y,i; so
//   residual = E(t) - E(0) + eps ruptures - W(t)
// is zero up to integrator error. Its size relative to scale() is the run's energy error.
#pragma once

#include <cmath>
#include <cstdint>

#include "engine/state_stream.h"

namespace wetgran::engine {

class EnergyLedger {
 public:
  void start(double energy, double power) {
    e0_ = energy;
    power_prev_ = power;
  }
  void add_power(double power, double dt) {
    work_ += 0.5 * dt * (power_prev_ + power);
    power_prev_ = power;
  }
  double work() const { return work_; }
  double residual(double energy, double dissipated) const { return energy - e0_ + dissipated - work_; }
  // Normalisation of the residual: the energy that flowed through the system plus a floor of
  // 0.01 F_c D per disk, so that a quiet, undriven box is measured on a sensible scale.
  double scale(double dissipated, int n) const { return std::abs(work_) + dissipated + 0.01 * n; }

  void save(StateWriter& w) const {
    w.put(e0_);
    w.put(work_);
    w.put(power_prev_);
  }
  void restore(StateReader& r) {
    r.get(e0_);
    r.get(work_);
    r.get(power_prev_);
  }

 private:
  double e0_ = 0, work_ = 0, power_prev_ = 0;
};

}  // namespace wetgran::engine
