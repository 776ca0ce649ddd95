// The arrest-stress prediction: nu(phi, eps), its domain, and the ratios with their uncertainties.
#include <gtest/gtest.h>

#include <cmath>

#include "wetgran/analysis/theory.h"

namespace wa = wetgran::analysis;

TEST(Theory, NuAtThePapersPoint) {
  EXPECT_NEAR(wa::nu_theory(0.78, 0.05), 1.953, 5e-4);  // the reference nu ~ 1.95 at phi = 0.78, eps = 0.05
  // By hand: sqrt(0.78/0.06) = sqrt(13), ln(4*0.05/3) = ln(1/15).
  EXPECT_NEAR(wa::nu_theory(0.78, 0.05), 0.2 * std::sqrt(13.0) * std::log(15.0), 1e-12);
}

TEST(Theory, ParametersAreParameters) {
  wa::TheoryParams p;
  p.B = 0.1;
  EXPECT_NEAR(wa::nu_theory(0.78, 0.05, p), wa::nu_theory(0.78, 0.05) / 2, 1e-12);
  p = {};
  p.phi_rcp = 0.86;
  EXPECT_NEAR(wa::nu_theory(0.78, 0.05, p), 0.2 * std::sqrt(0.78 / 0.08) * std::log(15.0), 1e-12);
  EXPECT_NO_THROW(wa::nu_theory(0.85, 0.05, p));
}

TEST(Theory, UndefinedRangesAreClearErrors) {
  for (double phi : {0.84, 0.85, 0.0, -0.1, std::nan("")}) {
    EXPECT_THROW(wa::nu_theory(phi, 0.05), std::domain_error) << phi;
    const auto why = wa::theory_domain_error(phi, 0.05);
    ASSERT_TRUE(why.has_value()) << phi;
    EXPECT_NE(why->find("phi_rcp"), std::string::npos) << *why;
  }
  for (double eps : {0.75, 0.9, 0.0, -0.01}) {
    EXPECT_THROW(wa::nu_theory(0.78, eps), std::domain_error) << eps;
    const auto why = wa::theory_domain_error(0.78, eps);
    ASSERT_TRUE(why.has_value()) << eps;
    EXPECT_NE(why->find("3/4"), std::string::npos) << *why;
  }
  EXPECT_FALSE(wa::theory_domain_error(0.839, 0.749).has_value());
  EXPECT_GT(wa::nu_theory(0.839, 0.749), 0);
}

TEST(Theory, RatiosAndTheirUncertainties) {
  const double sigma_a = 0.09, err = 0.003, phi = 0.78, eps = 0.05, n_a = 194.0 / 400;
  const auto t = wa::compare_with_theory(sigma_a, err, phi, eps, n_a);
  ASSERT_TRUE(t.defined);
  const double nu = 0.2 * std::sqrt(13.0) * std::log(15.0);
  EXPECT_NEAR(t.nu, nu, 1e-12);
  EXPECT_NEAR(t.nu_err_sys, nu * 0.1, 1e-12);
  EXPECT_NEAR(t.sigma_a_pred, n_a * nu * eps, 1e-12);
  EXPECT_NEAR(t.ratio_na, sigma_a / (n_a * nu * eps), 1e-12);
  EXPECT_NEAR(t.ratio_na_err, err / (n_a * nu * eps), 1e-12);
  EXPECT_NEAR(t.ratio_na_err_sys, t.ratio_na * 0.1, 1e-12);
  EXPECT_NEAR(t.ratio_na_err_total, std::hypot(t.ratio_na_err, t.ratio_na_err_sys), 1e-12);
  EXPECT_NEAR(t.ratio_phi, sigma_a / (phi * nu * eps), 1e-12);
  EXPECT_NEAR(t.ratio_phi_err, err / (phi * nu * eps), 1e-12);
  // The paper's reference point: 0.09 against n_a nu eps ~ 0.094 (n_a = 0.78 / mean disk area).
  const auto paper = wa::compare_with_theory(0.09, 0.003, 0.78, 0.05, 0.78 / 0.8072);
  EXPECT_NEAR(paper.sigma_a_pred, 0.094, 0.001);
  EXPECT_NEAR(paper.ratio_na, 0.95, 0.01);
}

TEST(Theory, ComparisonOutsideTheDomainSaysWhy) {
  const auto t = wa::compare_with_theory(0.1, 0.01, 0.86, 0.05, 1.0);
  EXPECT_FALSE(t.defined);
  EXPECT_NE(t.reason.find("phi"), std::string::npos);
  EXPECT_EQ(t.nu, 0);  // never NaN
}
