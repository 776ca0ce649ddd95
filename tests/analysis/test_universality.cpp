// The fit of B in nu_cosine = B g(phi, eps): recovered from points generated with a known B, its error
// against the closed form and across replicas, chi2_dof against a hand computation, which points are used,
// and the document's JSON.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "synthetic_cosine.h"
#include "wetgran/analysis.h"
#include "wetgran/run/run_spec.h"

namespace wa = wetgran::analysis;
using nlohmann::json;

namespace {

// g written out here, so the test does not check theory.h against itself.
double g_of(double phi, double eps) { return -std::sqrt(phi / (0.84 - phi)) * std::log(4 * eps / 3); }

struct Grid {
  double phi, eps;
};
const std::vector<Grid> kGrid = {{0.70, 0.02}, {0.74, 0.05}, {0.78, 0.05}, {0.80, 0.1}, {0.82, 0.2}, {0.76, 0.3}};

// A critical-force document at (phi, eps, L) with the given nu_cosine and error (F_c consistent with them).
wa::CriticalForce point(double phi, double eps, double L, double nu, double err) {
  wa::CriticalForce c;
  c.phi = phi;
  c.eps = eps;
  c.L = L;
  c.reading = wa::Reading::Sustained;
  c.F_c = nu * 8 * eps / L;
  c.F_c_err = err * 8 * eps / L;
  c.nu_cosine = nu;
  c.nu_cosine_err = err;
  return c;
}

// Points nu = B g + Gaussian noise of standard deviation rel * B g, with that standard deviation as error.
std::vector<wa::CriticalForce> noisy_points(double B, double rel, std::mt19937_64& rng, int repeats = 1) {
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<wa::CriticalForce> out;
  for (int k = 0; k < repeats; ++k)
    for (const auto& p : kGrid) {
      const double nu = B * g_of(p.phi, p.eps), err = rel * nu;
      out.push_back(point(p.phi, p.eps, 18 + k, nu + err * n01(rng), err));
    }
  return out;
}

double closed_form_B_err(const std::vector<wa::CriticalForce>& pts) {
  double S = 0;
  for (const auto& c : pts) S += std::pow(g_of(c.phi, c.eps) / c.nu_cosine_err, 2);
  return 1 / std::sqrt(S);
}

}  // namespace

TEST(Universality, ShapeIsTheTheoryWithoutItsPrefactor) {
  for (const auto& p : kGrid) {
    EXPECT_NEAR(wa::nu_theory_shape(p.phi, p.eps), g_of(p.phi, p.eps), 1e-12);
    EXPECT_DOUBLE_EQ(wa::nu_theory(p.phi, p.eps), 0.2 * wa::nu_theory_shape(p.phi, p.eps));
  }
  EXPECT_THROW(wa::nu_theory_shape(0.9, 0.05), std::domain_error);
}

TEST(Universality, ExactPointsGiveBExactlyWithZeroChi2) {
  std::vector<wa::CriticalForce> pts;
  for (const auto& p : kGrid) pts.push_back(point(p.phi, p.eps, 18, 0.23 * g_of(p.phi, p.eps), 0.05));
  const auto u = wa::universality(pts);
  EXPECT_NEAR(u.B, 0.23, 1e-12);
  EXPECT_NEAR(u.chi2_dof, 0, 1e-20);
  EXPECT_EQ(u.points_used, 6);
  EXPECT_NEAR(u.B_err, closed_form_B_err(pts), 1e-15);
  EXPECT_DOUBLE_EQ(u.B_paper, 0.20);
  EXPECT_DOUBLE_EQ(u.B_paper_err, 0.02);
  EXPECT_TRUE(u.warnings.empty());
}

TEST(Universality, RecoversAKnownBWithAnHonestError) {
  // 2000 replicas of 6 points with 10 % noise: the pulls (B - B_true) / B_err must have mean 0 and
  // standard deviation 1 (within their sampling error, about 0.016 for the sd).
  std::mt19937_64 rng(42);
  const double B_true = 0.23;
  double sum = 0, sum2 = 0;
  const int replicas = 2000;
  for (int r = 0; r < replicas; ++r) {
    const auto u = wa::universality(noisy_points(B_true, 0.1, rng));
    const double pull = (u.B - B_true) / u.B_err;
    sum += pull;
    sum2 += pull * pull;
  }
  const double mean = sum / replicas, sd = std::sqrt(sum2 / replicas - mean * mean);
  EXPECT_NEAR(mean, 0, 0.07);
  EXPECT_NEAR(sd, 1, 0.05);
}

TEST(Universality, ErrorScalesWithThePointErrorsAndTheirNumber) {
  std::mt19937_64 rng(7);
  const auto u1 = wa::universality(noisy_points(0.2, 0.1, rng));
  const auto u2 = wa::universality(noisy_points(0.2, 0.2, rng));
  EXPECT_NEAR(u2.B_err / u1.B_err, 2, 1e-12) << "errors twice as large";
  const auto u4 = wa::universality(noisy_points(0.2, 0.1, rng, 4));
  EXPECT_EQ(u4.points_used, 24);
  EXPECT_NEAR(u4.B_err / u1.B_err, 0.5, 1e-12) << "four times the points";
}

TEST(Universality, Chi2DofIsTheWeightedResidualSumOverPointsMinusOne) {
  // Three points with residuals worked out by hand: weights w_i = 1/s_i^2, B = sum w g y / sum w g^2.
  const std::vector<Grid> grid = {{0.70, 0.02}, {0.78, 0.05}, {0.82, 0.2}};
  const std::vector<double> y = {1.1, 2.3, 1.9}, s = {0.1, 0.2, 0.15};
  std::vector<wa::CriticalForce> pts;
  double Swgy = 0, Swgg = 0;
  for (std::size_t i = 0; i < 3; ++i) {
    pts.push_back(point(grid[i].phi, grid[i].eps, 18, y[i], s[i]));
    const double g = g_of(grid[i].phi, grid[i].eps);
    Swgy += g * y[i] / (s[i] * s[i]);
    Swgg += g * g / (s[i] * s[i]);
  }
  const double B = Swgy / Swgg;
  double chi2 = 0;
  for (std::size_t i = 0; i < 3; ++i) chi2 += std::pow((y[i] - B * g_of(grid[i].phi, grid[i].eps)) / s[i], 2);
  const auto u = wa::universality(pts);
  EXPECT_NEAR(u.B, B, 1e-12);
  EXPECT_NEAR(u.chi2, chi2, 1e-9);
  EXPECT_NEAR(u.chi2_dof, chi2 / 2, 1e-9);
  EXPECT_GT(u.chi2_dof, 1) << "the residuals were chosen beyond the errors";
}

TEST(Universality, WhichPointsAreListedAndFitted) {
  std::vector<wa::CriticalForce> pts;
  pts.push_back(point(0.78, 0.05, 18, 0.2 * g_of(0.78, 0.05), 0.1));
  pts.push_back(point(0.74, 0.05, 18, 0.2 * g_of(0.74, 0.05), 0.1));
  pts.push_back(point(0.80, 0.1, 18, 1.0, std::nan("")));  // F_c from one run
  pts.push_back(point(0.78, 0.05, 30, 5.0, 0.1));           // another L
  wa::CriticalForce none;                                   // no F_c
  none.phi = 0.7;
  none.eps = 0.05;
  none.L = 18;
  pts.push_back(none);

  auto u = wa::universality(pts, 18.0);
  ASSERT_TRUE(u.L);
  EXPECT_DOUBLE_EQ(*u.L, 18);
  EXPECT_EQ(u.points.size(), 3u) << "points with an F_c at L = 18";
  EXPECT_EQ(u.points_used, 2);
  EXPECT_NEAR(u.B, 0.2, 1e-12);
  ASSERT_FALSE(u.warnings.empty());
  EXPECT_NE(u.warnings[0].find("phi = 0.8, eps = 0.1, L = 18"), std::string::npos) << u.warnings[0];
  EXPECT_DOUBLE_EQ(u.points[0].phi, 0.74) << "sorted by L, eps, phi";

  u = wa::universality(pts);
  EXPECT_FALSE(u.L);
  EXPECT_EQ(u.points.size(), 4u);
  EXPECT_EQ(u.points_used, 3);

  u = wa::universality(std::vector<wa::CriticalForce>{none});
  EXPECT_TRUE(std::isnan(u.B));
  EXPECT_EQ(u.points_used, 0);
  EXPECT_EQ(u.warnings.back(), "no point to fit: B is not determined");
}

TEST(Universality, FromCosineRunsThroughCriticalForces) {
  // Per point and seed, runs held after a flowing start on a grid of forces 2 % of F apart; a seed's run
  // arrests below its own sustaining force F (1 + 0.03 n), F = 8 eps B g / L. The chain digest ->
  // critical_force (sustained reading) -> universality gives B back. Ramp runs that arrest at half of F
  // are given too: their reading is kept as F_c_ramp and does not enter B.
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01(0.0, 1.0);
  const double B_true = 0.25, L = 18;
  std::vector<wa::CriticalForce> pts;
  for (const auto& p : kGrid) {
    const double F = 8 * p.eps * B_true * g_of(p.phi, p.eps) / L;
    std::vector<wa::CosineDigest> runs;
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      const double own = F * (1 + 0.03 * n01(rng));
      for (int k = -6; k <= 6; ++k) {
        synth::CosineRun r = synth::ramp_run(seed, 3 * F, F * (1 + 0.02 * k), 100, F * (1 + 0.02 * k));
        r.time = 2000;
        r.arrested = r.force_amplitude < own;
        r.arrest_time = 900;
        r.phi = p.phi;
        r.eps = p.eps;
        std::string id = std::to_string(seed);  // appended piece by piece: GCC 12 warns (-Wrestrict) on chains of +
        id += "h";
        id += std::to_string(k);
        runs.push_back(wa::cosine_digest_from_result(synth::cosine_result(r), id));
      }
      synth::CosineRun ramp = synth::ramp_run(seed, 3 * F, 0.1 * F, 5000, 0.5 * F * (1 + 0.03 * n01(rng)));
      ramp.phi = p.phi;
      ramp.eps = p.eps;
      runs.push_back(wa::cosine_digest_from_result(synth::cosine_result(ramp), std::to_string(seed)));
    }
    pts.push_back(wa::critical_force(runs));
    EXPECT_EQ(pts.back().reading, wa::Reading::Sustained);
  }
  const auto u = wa::universality(pts);
  EXPECT_EQ(u.points_used, 6);
  EXPECT_NEAR(u.B, B_true, 4 * u.B_err_scaled);
  EXPECT_LT(u.B_err_scaled, 0.05 * B_true);
}

TEST(Universality, OnlySustainedPointsAreFitted) {
  std::vector<wa::CriticalForce> pts;
  for (const auto& p : kGrid) pts.push_back(point(p.phi, p.eps, 18, 0.23 * g_of(p.phi, p.eps), 0.05));
  wa::CriticalForce ramp = point(0.72, 0.05, 18, 0.1 * g_of(0.72, 0.05), 0.001);  // low, tiny error
  ramp.reading = wa::Reading::Ramp;
  pts.push_back(ramp);
  const auto u = wa::universality(pts);
  EXPECT_EQ(u.points.size(), 7u) << "listed";
  EXPECT_EQ(u.points_used, 6) << "not fitted";
  EXPECT_NEAR(u.B, 0.23, 1e-12);
  ASSERT_EQ(u.warnings.size(), 1u);
  EXPECT_NE(u.warnings[0].find("only the ramp reading"), std::string::npos) << u.warnings[0];
  EXPECT_NE(u.warnings[0].find("phi = 0.72"), std::string::npos) << u.warnings[0];
}

TEST(Universality, TheErrorShownIsScaledByChi2DofAboveOne) {
  // Exact points: chi2_dof = 0, the statistical error is shown.
  std::vector<wa::CriticalForce> exact;
  for (const auto& p : kGrid) exact.push_back(point(p.phi, p.eps, 18, 0.23 * g_of(p.phi, p.eps), 0.05));
  const auto e = wa::universality(exact);
  EXPECT_EQ(e.B_err_shown, "statistical");
  EXPECT_DOUBLE_EQ(e.B_err_scaled, e.B_err);
  // Points scattered by 20 % around B g with 5 % errors: chi2_dof > 1, B_err_scaled = B_err sqrt(chi2_dof).
  std::vector<wa::CriticalForce> scattered;
  const double off[] = {1.2, 0.8, 1.1, 0.9, 1.25, 0.85};
  for (std::size_t i = 0; i < kGrid.size(); ++i) {
    const double nu = 0.23 * g_of(kGrid[i].phi, kGrid[i].eps);
    scattered.push_back(point(kGrid[i].phi, kGrid[i].eps, 18, nu * off[i], 0.05 * nu));
  }
  const auto s = wa::universality(scattered);
  ASSERT_GT(s.chi2_dof, 1);
  EXPECT_EQ(s.B_err_shown, "scaled by sqrt(chi2_dof)");
  EXPECT_NEAR(s.B_err_scaled, s.B_err * std::sqrt(s.chi2_dof), 1e-15);
  const json j = wa::to_json(s);
  EXPECT_EQ(j["B_err_shown"], "scaled by sqrt(chi2_dof)");
  EXPECT_DOUBLE_EQ(j["B_err_scaled"].get<double>(), s.B_err_scaled);
  EXPECT_DOUBLE_EQ(j["B_err"].get<double>(), s.B_err);
}

TEST(Universality, FittedPointsOfSeveralBoxSizesWarn) {
  std::vector<wa::CriticalForce> pts = {point(0.78, 0.05, 18, 0.2 * g_of(0.78, 0.05), 0.1),
                                        point(0.74, 0.05, 18, 0.2 * g_of(0.74, 0.05), 0.1),
                                        point(0.74, 0.05, 30, 0.2 * g_of(0.74, 0.05), 0.1)};
  const auto all = wa::universality(pts);
  ASSERT_EQ(all.warnings.size(), 1u);
  EXPECT_NE(all.warnings[0].find("mix box sizes L = 18, 30"), std::string::npos) << all.warnings[0];
  EXPECT_TRUE(wa::universality(pts, 18.0).warnings.empty());
}

TEST(Universality, JsonRoundTripIsExactAndErrorsNameThePath) {
  std::mt19937_64 rng(3);
  auto pts = noisy_points(0.2, 0.1, rng);
  pts[1].nu_cosine_err = std::nan("");
  for (const auto& u : {wa::universality(pts), wa::universality(pts, 18.0)}) {
    const json once = wa::to_json(u);
    const json twice = wa::to_json(wa::universality_from_json(once));
    EXPECT_EQ(once.dump(), twice.dump());
  }
  const json empty = wa::to_json(wa::universality(std::vector<wa::CriticalForce>{}));
  EXPECT_TRUE(empty["B"].is_null());
  EXPECT_EQ(wa::to_json(wa::universality_from_json(empty)).dump(), empty.dump());

  json bad = wa::to_json(wa::universality(pts));
  bad["points"][2].erase("F_c");
  try {
    wa::universality_from_json(bad);
    FAIL() << "accepted a point without F_c";
  } catch (const wetgran::ValidationError& e) {
    EXPECT_EQ(e.field(), "points[2].F_c");
  }
}
