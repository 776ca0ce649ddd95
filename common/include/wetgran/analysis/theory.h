// The arrest-stress prediction (paper §II, Eqs. 3-4; docs/analysis.md, Theory):
//   nu(phi, eps)  = -B sqrt(phi / (phi_rcp - phi)) ln(4 eps / 3)   ruptures per disk per unit strain
//   sigma_a_pred  = n_a nu eps                                      F_c/D
// defined only for 0 < phi < phi_rcp and 0 < eps < 3/4 (where nu > 0). Outside, the functions say so
// (std::domain_error, or defined = false with the reason); they never return NaN.
#pragma once

#include <optional>
#include <string>

namespace wetgran::analysis {

struct TheoryParams {
  double B = 0.20, B_err = 0.02;  // prefactor of nu and its uncertainty (paper Eq. 4)
  double phi_rcp = 0.84;          // random close packing of the bidisperse mixture
};

// Why the formula is undefined at (phi, eps), or empty when it is defined.
std::optional<std::string> theory_domain_error(double phi, double eps, const TheoryParams& p = {});

// nu(phi, eps); throws std::domain_error with the reason outside the domain.
double nu_theory(double phi, double eps, const TheoryParams& p = {});

// The shape g(phi, eps) = -sqrt(phi / (phi_rcp - phi)) ln(4 eps / 3) of nu = B g, without the prefactor
// (the regressor of the fit of B, universality.h); p.B is not used. Throws std::domain_error as nu_theory.
double nu_theory_shape(double phi, double eps, const TheoryParams& p = {});

// sigma_a against the theory. Uncertainties are kept apart:
//   *_err     statistical: sigma_a_err propagated (n_a, phi and eps are exact inputs);
//   *_err_sys systematic:  B_err propagated (nu is proportional to B, so the relative term is B_err/B);
//   *_err_total both in quadrature.
struct TheoryComparison {
  bool defined = false;
  std::string reason;  // when not defined
  double nu = 0, nu_err_sys = 0;
  double sigma_a_pred = 0, sigma_a_pred_err_sys = 0;
  double ratio_na = 0, ratio_na_err = 0, ratio_na_err_sys = 0, ratio_na_err_total = 0;      // sigma_a / (n_a nu eps)
  double ratio_phi = 0, ratio_phi_err = 0, ratio_phi_err_sys = 0, ratio_phi_err_total = 0;  // sigma_a / (phi nu eps)
};

TheoryComparison compare_with_theory(double sigma_a, double sigma_a_err, double phi, double eps, double n_a,
                                     const TheoryParams& p = {});

}  // namespace wetgran::analysis
