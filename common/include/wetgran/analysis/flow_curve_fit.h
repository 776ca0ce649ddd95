// Fits of a flow curve sigma(shear_rate) (docs/analysis.md, Fits; paper §III.C and §IV.A):
//   * weighted linear least squares  sigma = a + b shear_rate^p  (p = 2: the paper's a + b gd^2, Bagnold);
//   * Herschel-Bulkley               sigma = a + K shear_rate^n  with n free, by Levenberg-Marquardt
//     (Eigen's unsupported LevenbergMarquardt module).
// Weights are 1 / err^2 with err the standard error across runs of each point; covariances are the
// plain (X^T W X)^-1, not rescaled by chi2/dof, which is reported beside them for the reader to judge.
#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

namespace wetgran::analysis {

// Points with standard errors: shear_rate in 1/tau, value and err in F_c/D.
struct FlowCurve {
  std::vector<double> shear_rate, value, err;
  std::size_t size() const { return shear_rate.size(); }
};

struct LinearFit {
  double exponent = 2;  // p in a + b shear_rate^p
  double a = 0, b = 0;  // a in F_c/D, b in F_c/D tau^p
  double var_a = 0, var_b = 0, cov_ab = 0;
  double chi2 = 0;
  int dof = 0;                    // points - 2
  std::vector<double> residuals;  // value - model, per point (F_c/D)

  double a_err() const;
  double b_err() const;
  double chi2_dof() const;  // NaN when dof = 0
};

// Throws std::invalid_argument for fewer than 2 points, a non-positive or non-finite err, mismatched sizes
// or a singular design (all shear rates equal).
LinearFit fit_offset_power(const FlowCurve& curve, double exponent);
inline LinearFit fit_quadratic(const FlowCurve& curve) { return fit_offset_power(curve, 2.0); }

struct HerschelBulkleyFit {
  double a = 0, K = 0, n = 0;  // a (the offset sigma_a) in F_c/D, K in F_c/D tau^n, n dimensionless
  // Parameter covariance (order a, K, n) from the weighted Jacobian at the minimum; NaN when singular.
  std::array<std::array<double, 3>, 3> cov{};
  double chi2 = 0;
  int dof = 0;  // points - 3
  bool converged = false;
  std::string status;  // Levenberg-Marquardt's stopping reason
  std::vector<double> residuals;

  double a_err() const;
  double K_err() const;
  double n_err() const;
  double chi2_dof() const;  // NaN when dof = 0
  // The failure the paper describes: a very small exponent and a steep fall at the origin, which drags
  // the offset below zero. Flagged, never silently "fixed".
  bool n_below_1() const { return n < 1; }
  bool negative_offset() const { return a < 0; }
  // Three rates for three parameters: the curve passes through every point, so n and K are not measured
  // (no errors, any exponent fits) however plausible they look.
  bool no_degrees_of_freedom() const { return dof <= 0; }
  bool flagged() const { return n_below_1() || negative_offset() || no_degrees_of_freedom(); }
};

// Herschel-Bulkley with free n. Starts Levenberg-Marquardt from several exponents (each with the exact
// linear (a, K) at that exponent) and keeps the lowest chi2, so a local minimum near one start does not
// decide the answer. Needs at least 3 points with positive shear rates; throws std::invalid_argument.
HerschelBulkleyFit fit_herschel_bulkley(const FlowCurve& curve);

}  // namespace wetgran::analysis
