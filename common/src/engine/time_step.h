// The time step: automatic from the stiffest contact (a fraction of the collision time of two small
// disks), or the explicit one of the spec.
//
// For F = k delta^alpha and reduced mass mu, a head-on impact at speed v reaches
//   delta_max = ((alpha + 1) mu v^2 / (2 k))^(1/(alpha+1))  and lasts  t_c ~ 3 delta_max / v
// (exactly 2.94 delta_max / v for Hertz, pi delta_max / v for a linear spring). Disks pressed by the
// capillary force sit at delta_s = (F_c/k)^(1/alpha) and oscillate with period
//   T_s = 2 pi sqrt(mu / (alpha k delta_s^(alpha-1))).
// The conservative impact speed is v = 1 + 2 shear_rate D (D/tau): capillary pull-in reaches about
// sqrt(2 eps / mu) < 1, and neighbours two diameters apart in the flow close in at 2 shear_rate D.
// Collisions are local, also across the Lees-Edwards boundary (images move with the flow), so the
// box size does not enter: the same physics gets the same dt at every L.
// The collision time is min(t_c, T_s); the automatic dt is 1/50 of it.
#pragma once

#include <algorithm>
#include <cmath>

#include "wetgran/units.h"

namespace wetgran::engine {

inline constexpr double kStepsPerCollision = 50.0;

// Stiffness of the softest pair, two small disks: C sqrt(R_s R_s / (R_s + R_s)) (hertz_repulsion.h).
inline double small_pair_stiffness(double C) {
  const double rs = units::kRadiusSmall;
  return C * std::sqrt(rs * rs / (2.0 * rs));
}

// Overlap at which the repulsion of two small disks balances F_c: delta_s = (F_c / k)^(1/alpha), in D.
inline double static_capillary_overlap(double C, double alpha) {
  return std::pow(units::kCapillaryForce / small_pair_stiffness(C), 1.0 / alpha);
}

// min(t_c, T_s) in tau, as above.
inline double collision_time(double C, double alpha, double shear_rate) {
  const double rs = units::kRadiusSmall;
  const double k = small_pair_stiffness(C);
  const double mass = units::kPi * units::kDensity * rs * rs;
  const double mu = 0.5 * mass;
  const double v = 1.0 + 2.0 * shear_rate;
  const double delta_max = std::pow((alpha + 1.0) * mu * v * v / (2.0 * k), 1.0 / (alpha + 1.0));
  const double t_c = 3.0 * delta_max / v;
  const double delta_s = static_capillary_overlap(C, alpha);
  const double t_s = 2.0 * units::kPi * std::sqrt(mu / (alpha * k * std::pow(delta_s, alpha - 1.0)));
  return std::min(t_c, t_s);
}

inline double auto_time_step(double C, double alpha, double shear_rate) {
  return collision_time(C, alpha, shear_rate) / kStepsPerCollision;
}

// The dt a run uses: the explicit dt when positive, else the automatic one times dt_factor.
inline double time_step_used(double dt, double dt_factor, double C, double alpha, double shear_rate) {
  return dt > 0 ? dt : auto_time_step(C, alpha, shear_rate) * dt_factor;
}

}  // namespace wetgran::engine
