// Automatic time step from the stiffest contact: a fraction of the collision time of two small disks.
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
// dt = min(t_c, T_s) / 50.
#pragma once

#include <algorithm>
#include <cmath>

#include "wetgran/units.h"

namespace wetgran::engine {

inline constexpr double kStepsPerCollision = 50.0;

inline double auto_time_step(double C, double alpha, double shear_rate) {
  const double rs = units::kRadiusSmall;
  const double k = C * std::sqrt(rs * rs / (2.0 * rs));
  const double mass = units::kPi * units::kDensity * rs * rs;
  const double mu = 0.5 * mass;
  const double v = 1.0 + 2.0 * shear_rate;
  const double delta_max = std::pow((alpha + 1.0) * mu * v * v / (2.0 * k), 1.0 / (alpha + 1.0));
  const double t_c = 3.0 * delta_max / v;
  const double delta_s = std::pow(units::kCapillaryForce / k, 1.0 / alpha);
  const double t_s = 2.0 * units::kPi * std::sqrt(mu / (alpha * k * std::pow(delta_s, alpha - 1.0)));
  return std::min(t_c, t_s) / kStepsPerCollision;
}

}  // namespace wetgran::engine
