// Units and sign conventions of wetgran. They are defined here once; every other file refers here.
//
// Units (paper §III): mean disk diameter D = 1, capillary force F_c = 1, areal mass density rho = 1.
//   length  D                     time   tau = sqrt(rho D^3 / F_c) = 1
//   mass    rho D^2               energy F_c D
//   stress  F_c / D (2D stress: force per length)   shear rate 1/tau
//
// Geometry: square box [0,L) x [0,L). The shear gradient is along x, the flow along y.
//   Ideal profile v_y(x) = shear_rate * (x - L/2). Periodic in y; Lees-Edwards in x: the image of the
//   box at x + L is displaced by +Delta(t) = shear_rate * L * t (mod L) in y and moves with
//   +shear_rate * L in y. Velocities are lab-frame (boundary-driven shear, no SLLOD).
//
// Pair vectors: r_ij = r_j - r_i (from i to j, minimum Lees-Edwards image); f_ij is the scalar force of
//   i on j along e_ij = r_ij/|r_ij|: positive = repulsive, negative = attractive.
//
// Stress: Pi_ab = (1/L^2) [ sum_i m_i c_ia c_ib + sum_{i<j} r_ij,a F_ij,b ] is pressure-like (positive when
//   compressive); c is the velocity relative to the mass-weighted mean of the disk's stripe.
//   Reported: sigma_xx = Pi_xx, sigma_yy = Pi_yy, sigma_xy = -Pi_xy, sigma_yx = -Pi_yx, so that
//   sigma_xy > 0 in steady shear and the injected power is sigma_xy * shear_rate * L^2.
#pragma once

#include <numbers>

namespace wetgran::units {

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kRadiusSmall = 5.0 / 12.0;  // R_s; R_l / R_s = 1.4 and (R_s + R_l) = 1 = D
inline constexpr double kRadiusLarge = 7.0 / 12.0;  // R_l
inline constexpr double kCapillaryForce = 1.0;      // F_c
inline constexpr double kDensity = 1.0;             // rho (areal)
// Mean disk area of the 1:1 mixture, pi (R_s^2 + R_l^2) / 2.
inline constexpr double kMeanDiskArea = kPi * (kRadiusSmall * kRadiusSmall + kRadiusLarge * kRadiusLarge) / 2.0;
inline constexpr int kStripes = 10;  // profile stripes of width L/10 along x, from x = 0 to x = L

// The units above as human-readable output (tables, summaries) names them. The unit of force, the
// capillary force, is written F_cap where the cosine protocol's critical force F_c is shown beside it.
inline constexpr char kForceUnit[] = "F_cap";
inline constexpr char kLengthUnit[] = "D";
inline constexpr char kTimeUnit[] = "tau";
inline constexpr char kStressUnit[] = "F_c/D";
inline constexpr char kShearRateUnit[] = "1/tau";
inline constexpr char kEnergyUnit[] = "F_c D";
inline constexpr char kQuadraticCoefficientUnit[] = "F_c tau^2/D";  // b of sigma = a + b shear_rate^2
inline constexpr char kHerschelBulkleyKUnit[] = "F_c tau^n/D";    // K of sigma = a + K shear_rate^n
inline constexpr char kNumberDensityUnit[] = "1/D^2";               // n_a, disks per area
inline constexpr char kRuptureRateUnit[] = "ruptures per disk per unit strain";  // nu
inline constexpr char kCpuTimeUnit[] = "s";  // CPU and wall-clock time of the machine, not tau

}  // namespace wetgran::units
