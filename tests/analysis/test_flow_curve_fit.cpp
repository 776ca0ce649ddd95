// Weighted a + b gd^2 and Herschel-Bulkley fits on synthetic flow curves with known parameters and noise.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wetgran/analysis/flow_curve_fit.h"

namespace wa = wetgran::analysis;

namespace {

const std::vector<double> kCurveRates = {0.01, 0.02, 0.05, 0.1, 0.2};
constexpr double kA = 0.09, kB = 6.0;  // the paper's sigma_xy = 0.09 + 6 gd^2

wa::FlowCurve noisy_quadratic(double sigma, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, sigma);
  wa::FlowCurve c;
  for (double gd : kCurveRates) {
    c.shear_rate.push_back(gd);
    c.value.push_back(kA + kB * gd * gd + g(rng));
    c.err.push_back(sigma);
  }
  return c;
}

}  // namespace

TEST(QuadraticFit, MatchesTheClosedFormWeightedSolution) {
  const wa::FlowCurve c{{0.02, 0.05, 0.1, 0.2}, {0.093, 0.101, 0.148, 0.33}, {0.002, 0.003, 0.004, 0.01}};
  double S = 0, Sx = 0, Sxx = 0, Sy = 0, Sxy = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double w = 1 / (c.err[i] * c.err[i]), x = c.shear_rate[i] * c.shear_rate[i];
    S += w, Sx += w * x, Sxx += w * x * x, Sy += w * c.value[i], Sxy += w * x * c.value[i];
  }
  const double det = S * Sxx - Sx * Sx;
  const auto fit = wa::fit_quadratic(c);
  EXPECT_NEAR(fit.a, (Sxx * Sy - Sx * Sxy) / det, 1e-12);
  EXPECT_NEAR(fit.b, (S * Sxy - Sx * Sy) / det, 1e-10);
  EXPECT_NEAR(fit.a_err(), std::sqrt(Sxx / det), 1e-12);
  EXPECT_NEAR(fit.b_err(), std::sqrt(S / det), 1e-10);
  EXPECT_NEAR(fit.cov_ab, -Sx / det, 1e-10);
  EXPECT_EQ(fit.dof, 2);
  double chi2 = 0;
  for (std::size_t i = 0; i < c.size(); ++i) {
    const double r = c.value[i] - fit.a - fit.b * c.shear_rate[i] * c.shear_rate[i];
    EXPECT_NEAR(fit.residuals[i], r, 1e-12);
    chi2 += r * r / (c.err[i] * c.err[i]);
  }
  EXPECT_NEAR(fit.chi2, chi2, 1e-9);
  EXPECT_NEAR(fit.chi2_dof(), chi2 / 2, 1e-9);
}

TEST(QuadraticFit, RecoversAAndBWithinTheirReportedErrors) {
  std::mt19937_64 rng(42);
  const auto fit = wa::fit_quadratic(noisy_quadratic(0.002, rng));
  EXPECT_LT(std::abs(fit.a - kA), 3 * fit.a_err());
  EXPECT_LT(std::abs(fit.b - kB), 3 * fit.b_err());
  EXPECT_GT(fit.a_err(), 0);
  EXPECT_LT(fit.a_err(), 0.002);  // five points at 0.002 each pin the offset better than one point
}

// Over many replicas the 1-sigma interval must cover the true value in 68.3 % of cases: the error bar
// is honest, neither inflated nor optimistic. 4000 replicas: binomial sd 0.74 %, bounds at 4 sd.
TEST(QuadraticFit, OneSigmaIntervalCovers68PercentOfReplicas) {
  std::mt19937_64 rng(2015);
  const int replicas = 4000;
  int cover_a = 0, cover_b = 0;
  double chi2_dof = 0;
  for (int r = 0; r < replicas; ++r) {
    const auto fit = wa::fit_quadratic(noisy_quadratic(0.002, rng));
    cover_a += std::abs(fit.a - kA) <= fit.a_err();
    cover_b += std::abs(fit.b - kB) <= fit.b_err();
    chi2_dof += fit.chi2_dof() / replicas;
  }
  EXPECT_NEAR(cover_a / double(replicas), 0.6827, 0.03);
  EXPECT_NEAR(cover_b / double(replicas), 0.6827, 0.03);
  EXPECT_NEAR(chi2_dof, 1.0, 0.06);
}

TEST(QuadraticFit, RejectsTooFewOrUnweightablePoints) {
  EXPECT_THROW(wa::fit_quadratic({{0.1}, {0.1}, {0.01}}), std::invalid_argument);
  EXPECT_THROW(wa::fit_quadratic({{0.1, 0.2, 0.3}, {0.1, 0.2, 0.3}, {0.01, 0.0, 0.01}}), std::invalid_argument);
  EXPECT_THROW(wa::fit_quadratic({{0.1, 0.1, 0.1}, {0.1, 0.2, 0.3}, {0.01, 0.01, 0.01}}), std::invalid_argument);
  EXPECT_THROW(wa::fit_quadratic({{0.1, 0.2}, {0.1, 0.2, 0.3}, {0.01, 0.01}}), std::invalid_argument);
}

TEST(HerschelBulkley, RecoversTheExponentOnCleanData) {
  for (double n : {0.5, 1.5, 2.0, 2.5}) {
    wa::FlowCurve c;
    for (double gd : {0.005, 0.01, 0.02, 0.04, 0.08, 0.12, 0.16, 0.2}) {
      c.shear_rate.push_back(gd);
      c.value.push_back(0.09 + 4.0 * std::pow(gd, n));
      c.err.push_back(0.001);
    }
    const auto hb = wa::fit_herschel_bulkley(c);
    EXPECT_TRUE(hb.converged) << n << ": " << hb.status;
    EXPECT_NEAR(hb.n, n, 1e-6) << n;
    EXPECT_NEAR(hb.a, 0.09, 1e-8) << n;
    EXPECT_NEAR(hb.K, 4.0, 1e-5) << n;
    EXPECT_LT(hb.chi2, 1e-10) << n;
    EXPECT_FALSE(hb.negative_offset()) << n;
    EXPECT_EQ(hb.n_below_1(), n < 1) << n;
  }
}

TEST(HerschelBulkley, ErrorsShrinkWithTheNoise) {
  std::mt19937_64 rng(7);
  auto curve = [&](double sigma) {
    std::normal_distribution<double> g(0.0, sigma);
    wa::FlowCurve c;
    for (double gd : {0.01, 0.02, 0.04, 0.08, 0.12, 0.16, 0.2}) {
      c.shear_rate.push_back(gd);
      c.value.push_back(0.09 + 6 * gd * gd + g(rng));
      c.err.push_back(sigma);
    }
    return c;
  };
  const auto loud = wa::fit_herschel_bulkley(curve(1e-3)), quiet = wa::fit_herschel_bulkley(curve(1e-5));
  EXPECT_LT(quiet.n_err(), loud.n_err() / 10);
  EXPECT_LT(std::abs(quiet.n - 2), 5 * quiet.n_err());
}

// Paper §III.C: with n free, a flow curve that falls steeply towards the origin (shear thinning at large
// eps) drives the exponent to ~0.1-0.2 and the offset below zero, while a + b gd^2 keeps a positive
// offset. The fit must report this, flagged.
TEST(HerschelBulkley, FlagsTheNegativeOffsetFailure) {
  wa::FlowCurve c;
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 2e-4);
  for (double gd : {0.005, 0.01, 0.02, 0.04, 0.07, 0.1, 0.15, 0.2}) {
    c.shear_rate.push_back(gd);
    c.value.push_back(-0.03 + 0.25 * std::pow(gd, 0.2) + g(rng));
    c.err.push_back(2e-4);
  }
  const auto hb = wa::fit_herschel_bulkley(c);
  EXPECT_TRUE(hb.converged) << hb.status;
  EXPECT_TRUE(hb.n_below_1());
  EXPECT_LT(hb.n, 0.5);
  EXPECT_TRUE(hb.negative_offset());
  EXPECT_TRUE(hb.flagged());
  EXPECT_GT(wa::fit_quadratic(c).a, 0);  // the paper's robust choice
}

// Three rates for three parameters: an exact interpolation whatever the data, flagged even when its
// exponent and offset look plausible; a fourth rate lifts the flag.
TEST(HerschelBulkley, FlagsAnInterpolationOfThreeRates) {
  wa::FlowCurve c{{0.02, 0.05, 0.1}, {0.1, 0.115, 0.16}, {0.005, 0.005, 0.005}};
  const auto three = wa::fit_herschel_bulkley(c);
  EXPECT_EQ(three.dof, 0);
  EXPECT_FALSE(three.negative_offset());
  EXPECT_TRUE(three.no_degrees_of_freedom());
  EXPECT_TRUE(three.flagged());
  c.shear_rate.push_back(0.2);
  c.value.push_back(0.34);
  c.err.push_back(0.005);
  const auto four = wa::fit_herschel_bulkley(c);
  EXPECT_EQ(four.dof, 1);
  EXPECT_FALSE(four.no_degrees_of_freedom());
  EXPECT_EQ(four.flagged(), four.n_below_1() || four.negative_offset());
}

TEST(HerschelBulkley, NeedsThreePositiveShearRates) {
  EXPECT_THROW(wa::fit_herschel_bulkley({{0.1, 0.2}, {0.1, 0.2}, {0.01, 0.01}}), std::invalid_argument);
  EXPECT_THROW(wa::fit_herschel_bulkley({{0.0, 0.1, 0.2}, {0.1, 0.2, 0.3}, {0.01, 0.01, 0.01}}), std::invalid_argument);
}
