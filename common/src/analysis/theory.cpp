#include "wetgran/analysis/theory.h"

#include <cmath>
#include <stdexcept>

#include "analysis/text.h"

namespace wetgran::analysis {

namespace {
constexpr double kEpsMax = 0.75;  // ln(4 eps / 3) < 0 only below eps = 3/4: above, nu would be negative
using text::number;

// The formula, written once: nu with the prefactor B (B = 1 gives the shape g exactly, since -1 * x is exact).
double nu_with_prefactor(double B, double phi, double eps, const TheoryParams& p) {
  if (auto why = theory_domain_error(phi, eps, p)) throw std::domain_error(*why);
  return -B * std::sqrt(phi / (p.phi_rcp - phi)) * std::log(4 * eps / 3);
}

}  // namespace

std::optional<std::string> theory_domain_error(double phi, double eps, const TheoryParams& p) {
  if (!std::isfinite(phi) || !(phi > 0) || !(phi < p.phi_rcp))
    return "nu(phi, eps) is defined only for 0 < phi < phi_rcp = " + number(p.phi_rcp) + ", got phi = " + number(phi);
  if (!std::isfinite(eps) || !(eps > 0) || !(eps < kEpsMax))
    return "nu(phi, eps) is defined only for 0 < eps < 3/4, got eps = " + number(eps);
  return std::nullopt;
}

double nu_theory(double phi, double eps, const TheoryParams& p) { return nu_with_prefactor(p.B, phi, eps, p); }

double nu_theory_shape(double phi, double eps, const TheoryParams& p) { return nu_with_prefactor(1.0, phi, eps, p); }

TheoryComparison compare_with_theory(double sigma_a, double sigma_a_err, double phi, double eps, double n_a,
                                     const TheoryParams& p) {
  TheoryComparison t;
  if (auto why = theory_domain_error(phi, eps, p)) {
    t.reason = *why;
    return t;
  }
  if (!(n_a > 0)) {
    t.reason = "the areal density n_a is not positive";
    return t;
  }
  t.defined = true;
  const double rel_sys = p.B_err / p.B;  // nu is proportional to B
  t.nu = nu_theory(phi, eps, p);
  t.nu_err_sys = t.nu * rel_sys;
  t.sigma_a_pred = n_a * t.nu * eps;
  t.sigma_a_pred_err_sys = t.sigma_a_pred * rel_sys;

  // ratio = sigma_a / P with P exact apart from B: the statistical term is sigma_a_err / P, the
  // systematic one |ratio| B_err / B (first order in B_err / B = 10 %).
  auto ratio = [&](double denominator, double& value, double& err, double& err_sys, double& err_total) {
    value = sigma_a / denominator;
    err = sigma_a_err / denominator;
    err_sys = std::abs(value) * rel_sys;
    err_total = std::hypot(err, err_sys);
  };
  ratio(n_a * t.nu * eps, t.ratio_na, t.ratio_na_err, t.ratio_na_err_sys, t.ratio_na_err_total);
  ratio(phi * t.nu * eps, t.ratio_phi, t.ratio_phi_err, t.ratio_phi_err_sys, t.ratio_phi_err_total);
  return t;
}

}  // namespace wetgran::analysis
