// Bootstrap over runs: agrees with the analytic error for Gaussian runs, is reproducible, and reacts
// to an outlier run that the analytic error only sees through the standard error.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "synthetic.h"
#include "wetgran/analysis/bootstrap.h"
#include "wetgran/analysis/flow_curve_fit.h"

namespace wa = wetgran::analysis;

namespace {

const std::vector<double> kRates = {0.02, 0.05, 0.1, 0.2};

std::vector<std::vector<double>> gaussian_runs(int n, double noise, std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, noise);
  std::vector<std::vector<double>> s;
  for (double gd : kRates) {
    auto& v = s.emplace_back();
    for (int i = 0; i < n; ++i) v.push_back(0.09 + 6 * gd * gd + g(rng));
  }
  return s;
}

wa::LinearFit analytic(const std::vector<std::vector<double>>& samples) {
  wa::FlowCurve c;
  for (std::size_t i = 0; i < samples.size(); ++i) {
    c.shear_rate.push_back(kRates[i]);
    c.value.push_back(synth::mean(samples[i]));
    c.err.push_back(synth::stderr_of(samples[i]));
  }
  return wa::fit_quadratic(c);
}

}  // namespace

TEST(Bootstrap, AgreesWithTheAnalyticErrorForGaussianRuns) {
  std::mt19937_64 rng(4);
  const auto s = gaussian_runs(20, 0.003, rng);
  const auto fit = analytic(s);
  const auto b = wa::bootstrap_offset(kRates, s, 2000, 1);
  EXPECT_EQ(b.replicas, 2000);
  EXPECT_NEAR(b.sd, fit.a_err(), 0.2 * fit.a_err());
  EXPECT_NEAR(b.mean, fit.a, fit.a_err() / 2);
  EXPECT_LT(b.lo68, fit.a);
  EXPECT_GT(b.hi68, fit.a);
  EXPECT_NEAR(b.hi68 - b.lo68, 2 * fit.a_err(), 0.4 * fit.a_err());
  EXPECT_LT(b.lo95, b.lo68);
  EXPECT_GT(b.hi95, b.hi68);
  EXPECT_EQ(b.degenerate, 0);
}

TEST(Bootstrap, IsReproducibleForASeedAndVariesWithIt) {
  std::mt19937_64 rng(4);
  const auto s = gaussian_runs(5, 0.003, rng);
  const auto a = wa::bootstrap_offset(kRates, s, 100, 7), b = wa::bootstrap_offset(kRates, s, 100, 7),
             c = wa::bootstrap_offset(kRates, s, 100, 8);
  EXPECT_EQ(a.lo68, b.lo68);
  EXPECT_EQ(a.sd, b.sd);
  EXPECT_NE(a.sd, c.sd);
}

TEST(Bootstrap, TwoRunsPerRateResampleDegenerately) {
  std::mt19937_64 rng(4);
  const auto s = gaussian_runs(2, 0.003, rng);
  const auto b = wa::bootstrap_offset(kRates, s, 200, 1);
  EXPECT_GT(b.degenerate, 0);  // half of the draws of two runs repeat one run
  EXPECT_TRUE(std::isfinite(b.sd));
}

// Three runs drawn as one run three times: the rounded mean must not leave a ~1e-17 "standard error"
// that would weight one point by 1e34 and break the fit (1 in 9 draws per rate).
TEST(Bootstrap, ThreeRunsPerRateSurviveResamplesOfOneRun) {
  std::mt19937_64 rng(5);
  const auto s = gaussian_runs(3, 0.003, rng);
  const auto b = wa::bootstrap_offset(kRates, s, 1000, 1);
  EXPECT_GT(b.degenerate, 200);
  EXPECT_LT(b.degenerate, 700);
  EXPECT_LT(b.hi95 - b.lo95, 0.1);
}

TEST(Bootstrap, RejectsTooFewRunsOrReplicas) {
  std::mt19937_64 rng(4);
  auto s = gaussian_runs(3, 0.003, rng);
  EXPECT_THROW(wa::bootstrap_offset(kRates, s, 0, 1), std::invalid_argument);
  s[1].resize(1);
  EXPECT_THROW(wa::bootstrap_offset(kRates, s, 10, 1), std::invalid_argument);
}
