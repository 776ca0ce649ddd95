// Error against CPU time: the subsets, the 1/sqrt(t) law and the projected cost of 5 % and 1 %.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "wetgran/analysis/error_vs_cpu.h"

namespace wa = wetgran::analysis;

namespace {

const std::vector<double> kCpuRates = {0.02, 0.05, 0.1, 0.2};

// 40 seeds per rate, 30 s each, Gaussian run noise around 0.09 + 6 gd^2.
std::vector<std::vector<wa::CostedRun>> costed(int seeds, double noise, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, noise);
  std::vector<std::vector<wa::CostedRun>> runs;
  for (double gd : kCpuRates) {
    auto& r = runs.emplace_back();
    for (int i = 0; i < seeds; ++i) r.push_back({true, 0.09 + 6 * gd * gd + g(rng), 30.0});
  }
  return runs;
}

// With equal noise sigma at the 4 rates and k runs each, the true error of the intercept is
// sqrt(sigma^2/k * Sxx / (4 Sxx - Sx^2)) with x = gd^2, and the CPU time is 4 k 30 s: c is known exactly.
double true_coefficient(double sigma) {
  double Sx = 0, Sxx = 0;
  for (double gd : kCpuRates) Sx += gd * gd, Sxx += gd * gd * gd * gd;
  return sigma * std::sqrt(Sxx / (4 * Sxx - Sx * Sx)) * std::sqrt(4 * 30.0);
}

}  // namespace

TEST(ErrorVsCpu, ProjectionFormula) {
  // err = c / sqrt(t): c = 1, target 5 % of 0.1 = 0.005 -> t = (1 / 0.005)^2.
  EXPECT_NEAR(*wa::cpu_seconds_for_relative_error(1.0, 0.1, 0.05), 40000.0, 1e-6);
  EXPECT_NEAR(*wa::cpu_seconds_for_relative_error(1.0, 0.1, 0.01), 1e6, 1e-3);
  EXPECT_FALSE(wa::cpu_seconds_for_relative_error(1.0, -0.1, 0.05).has_value());
  EXPECT_FALSE(wa::cpu_seconds_for_relative_error(0.0, 0.1, 0.05).has_value());
}

TEST(ErrorVsCpu, LawRecoversTheTrueCostOfPrecision) {
  const double sigma = 0.003, c_true = true_coefficient(sigma);

  const auto e = wa::error_vs_cpu(kCpuRates, costed(40, sigma, 1), 0.09);
  ASSERT_EQ(e.points.size(), 39u);  // k = 2 .. 40
  EXPECT_EQ(e.points.front().runs_per_rate, 2);
  EXPECT_EQ(e.points.back().runs, 160);
  EXPECT_DOUBLE_EQ(e.points.back().cpu_seconds, 160 * 30.0);
  EXPECT_DOUBLE_EQ(e.cpu_seconds_spent, 160 * 30.0);
  EXPECT_GT(e.points.back().effective_dof, e.points.front().effective_dof);
  ASSERT_TRUE(e.coefficient.has_value());
  EXPECT_NEAR(*e.coefficient / c_true, 1.0, 0.25);  // one data set: log(c / c_true) scatters by ~0.08
  ASSERT_TRUE(e.cpu_seconds_to_5pct && e.cpu_seconds_to_1pct);
  EXPECT_NEAR(*e.cpu_seconds_to_1pct / *e.cpu_seconds_to_5pct, 25.0, 1e-9);  // five times smaller error
  EXPECT_NEAR(*e.cpu_seconds_to_5pct, std::pow(*e.coefficient / (0.05 * 0.09), 2), 1e-6);
}

// The errors of small subsets are biased low (a standard error from 1-2 degrees of freedom). The law
// corrects each subset for it; the uncorrected law, recomputed here from the reported points with the
// same weights, must be further from the truth. 400 sets of 5 seeds: sd of a mean log ratio ~0.017.
TEST(ErrorVsCpu, SmallSubsetsDoNotPullTheLawDown) {
  const double sigma = 0.003, c_true = true_coefficient(sigma);
  double corrected = 0, naive = 0;
  const int sets = 400;
  for (int s = 0; s < sets; ++s) {
    const auto e = wa::error_vs_cpu(kCpuRates, costed(5, sigma, 100 + s), 0.09);
    double sum = 0, sum_w = 0;
    for (const auto& p : e.points) {
      sum += p.effective_dof * (std::log(p.sigma_a_err) + 0.5 * std::log(p.cpu_seconds));
      sum_w += p.effective_dof;
    }
    corrected += std::log(*e.coefficient / c_true) / sets;
    naive += (sum / sum_w - std::log(c_true)) / sets;
  }
  EXPECT_GT(corrected, naive + 0.05);
  // What remains is the optimism of any fit with weights estimated from 5 runs (docs/analysis.md).
  EXPECT_LT(std::abs(corrected), 0.35);
}

TEST(ErrorVsCpu, RunsWithoutValueCostTimeButAddNoSample) {
  auto runs = costed(4, 0.003, 2);
  runs[0].insert(runs[0].begin() + 1, {false, 0.0, 100.0});  // a banded run among the first seeds
  const auto e = wa::error_vs_cpu(kCpuRates, runs, 0.09);
  // k = 2 at the first rate holds one value: not fittable. k = 3 holds two.
  ASSERT_FALSE(e.points.empty());
  EXPECT_EQ(e.points.front().runs_per_rate, 3);
  EXPECT_DOUBLE_EQ(e.points.front().cpu_seconds, 3 * 4 * 30.0 - 30.0 + 100.0);
}

TEST(ErrorVsCpu, NoProjectionForANonPositiveArrestStress) {
  const auto e = wa::error_vs_cpu(kCpuRates, costed(5, 0.003, 3), -0.01);
  EXPECT_FALSE(e.cpu_seconds_to_5pct.has_value());
  EXPECT_FALSE(e.note.empty());
  const auto free = wa::error_vs_cpu(
      kCpuRates,
      [] {
        auto r = costed(5, 0.003, 3);
        for (auto& rate : r)
          for (auto& run : rate) run.cpu_seconds = 0;
        return r;
      }(),
      0.09);
  EXPECT_FALSE(free.coefficient.has_value());
  EXPECT_NE(free.note.find("CPU"), std::string::npos);
}
