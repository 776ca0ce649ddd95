// StressControl: the feedback law of the stress protocol (docs/engine.md, Protocols). The shear rate of the
// Lees-Edwards box is a dynamical variable driven by the imposed stress sigma_target(t) (stress_target.h)
// against the measured shear stress sigma_xy(t) (the sigma_xy a shear run reports: kinetic part relative to
// the stripe means plus the contact part, sign of units.h):
//
//   shear_rate = I + e / eta,   M dI/dt = L^2 e,   e = sigma_target - sigma_xy,
//   M = m L^2,  m = stress_inertia (F_c tau^2 / D),  eta = stress_damping (F_c tau / D),
//
// a barostat-like "mass" per area of the box (the integral part I, which makes the mean of sigma_xy the
// imposed stress in any steady state: I can only be steady when e averages to zero) and a damping part e/eta.
// Without the damping (eta -> infinity) a packing at rest of shear modulus G answers as an undamped oscillator
// of period 2 pi sqrt(m / G) (nothing in this model but a rupture dissipates, so the mode keeps its energy);
// with it, as one of damping ratio zeta = sqrt(G m) / (2 eta). In steady flow on a flow curve
// sigma(shear_rate) the rate relaxes without oscillating, with the time constant
// tau_g = m (1 / sigma' + 1 / eta), sigma' = d sigma / d shear_rate.
//
// Discretisation (one update per step, after step n's measurement at t_n): semi-implicit Euler,
//   I_{n+1} = I_n + dt e_n / m,   rate_{n+1} = I_{n+1} + e_n / eta,   strain_{n+1} = strain_n + dt rate_{n+1},
// and step n + 1 runs at the fixed rate rate_{n+1} (the box's offset at t_{n+1} is strain_{n+1} L mod L).
// The streaming profile follows the rate: when it changes by d, every disk's v_y gains d (x_i - L/2), so the
// velocities peculiar to the ideal profile, the dynamical state of the shear protocol's convention, are
// unchanged by the change of rate (kick). Then d(K' + U)/dt = shear_rate L^2 sigma_xy^ideal holds at every
// step as in a shear run, and the energy ledger's drive power is the shear's at the current rate.
#pragma once

#include "engine/particles.h"
#include "engine/state_stream.h"
#include "wetgran/run/run_spec.h"

namespace wetgran::engine {

class StressControl {
 public:
  explicit StressControl(const RunSpec& spec) : spec_(spec) {}

  double shear_rate() const { return rate_; }  // of the last step run (0 at t = 0: the packing is at rest)
  double strain() const { return strain_; }    // accumulated strain at the last step's end
  // The rate and strain of step n + 1 (at time step dt) from the measured sigma_xy at t = n dt: updates the
  // rate and strain and returns the change of rate, to be kicked into the velocities.
  double advance(double t, double sigma_xy, double dt);
  // v_y,i += d (x_i - L/2) for every disk (the streaming profile follows a change d of the rate).
  void kick(Particles& p, double d) const;

  void save(StateWriter& w) const {
    w.put(integral_);
    w.put(rate_);
    w.put(strain_);
  }
  void restore(StateReader& r) {
    r.get(integral_);
    r.get(rate_);
    r.get(strain_);
  }

 private:
  RunSpec spec_;
  double integral_ = 0, rate_ = 0, strain_ = 0;
};

}  // namespace wetgran::engine
