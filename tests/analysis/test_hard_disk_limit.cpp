// The hard-disk limit (wetgran/analysis/hard_disk_limit.h) and the analyses that say when runs are outside
// it: the ratio delta_s / s_c against a value computed here from the Hertz law, the fit's warning, and the
// choice of one model per point for the critical force (model_options.h).
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "synthetic.h"
#include "wetgran/analysis.h"
#include "wetgran/analysis/hard_disk_limit.h"
#include "wetgran/analysis/model_options.h"

namespace wa = wetgran::analysis;

namespace {

bool has(const std::vector<std::string>& warnings, const std::string& part) {
  for (const auto& w : warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

// The balance of F_cap = 1 against two small disks' Hertz repulsion k delta^alpha, k = C sqrt(R_s / 2),
// R_s = 5/12 D, divided by the bridge's reach eps.
double ratio_by_hand(double eps, double C, double alpha) {
  const double k = C * std::sqrt((5.0 / 12.0) / 2.0);
  return std::pow(1.0 / k, 1.0 / alpha) / eps;
}

}  // namespace

TEST(HardDiskLimit, RatioIsTheCapillaryOverlapOverTheBridgesReach) {
  for (double eps : {1e-4, 1e-3, 0.01, 0.05})
    for (double C : {1e3, 1e4, 1e6})
      for (double alpha : {0.5, 1.5}) {
        const double want = ratio_by_hand(eps, C, alpha);
        EXPECT_NEAR(wa::capillary_overlap_ratio(eps, C, alpha), want, 1e-12 * want) << eps << " " << C << " " << alpha;
      }
  EXPECT_TRUE(std::isnan(wa::capillary_overlap_ratio(0.0, 1e4, 1.5)));  // dry: no bridge
}

TEST(HardDiskLimit, WarnsAboveTheDocumentedRatioOnly) {
  // eps 0.05 at C 1e4: 0.072; eps 0.01: 0.36; C 1e6 at eps 0.01: 0.017
  EXPECT_LT(ratio_by_hand(0.05, 1e4, 1.5), wa::kHardDiskOverlapRatio);
  EXPECT_FALSE(wa::hard_disk_warning(0.05, 1e4, 1.5));
  ASSERT_TRUE(wa::hard_disk_warning(0.01, 1e4, 1.5));
  EXPECT_NE(wa::hard_disk_warning(0.01, 1e4, 1.5)->find("C = 10000"), std::string::npos);
  EXPECT_FALSE(wa::hard_disk_warning(0.01, 1e6, 1.5));
  EXPECT_FALSE(wa::hard_disk_warning(0.0, 1e3, 1.5));
  // the seed's alpha = 1/2 presses disks far less: delta_s = (F_cap / k)^2
  EXPECT_FALSE(wa::hard_disk_warning(1e-4, 1e4, 0.5));
}

TEST(HardDiskLimit, ModelOptionsGiveTheWarningOfTheirCAndAlpha) {
  const nlohmann::json soft = {{"C", 1e4}, {"alpha", 1.5}, {"integrator", "verlet"}};
  ASSERT_TRUE(wa::hard_disk_warning(0.01, soft));
  EXPECT_EQ(*wa::hard_disk_warning(0.01, soft), *wa::hard_disk_warning(0.01, 1e4, 1.5));
  EXPECT_FALSE(wa::hard_disk_warning(0.05, soft));
  EXPECT_FALSE(wa::hard_disk_warning(0.01, nlohmann::json{{"C", 1e6}, {"alpha", 1.5}}));
  // without either option the hardness is unknown: no warning
  EXPECT_FALSE(wa::hard_disk_warning(0.01, nlohmann::json{{"C", 1e4}}));
  EXPECT_FALSE(wa::hard_disk_warning(0.01, nlohmann::json{{"alpha", 1.5}}));
  EXPECT_FALSE(wa::hard_disk_warning(0.01, nlohmann::json::object()));
}

TEST(HardDiskLimit, AFitOfSoftDisksAtSmallEpsSaysSo) {
  std::mt19937_64 rng(3);
  const auto fit_at = [&](double eps, double C) {
    auto runs = synth::noisy_digests(synth::FlowLaw{}, {0.01, 0.02, 0.04, 0.07}, 3, 0.002, rng);
    for (auto& d : runs) {
      d.eps = eps;
      d.protocol = nlohmann::json{{"C", C}, {"alpha", 1.5}, {"strain", 10.0}}.dump();
    }
    return wa::fit_point(runs, wa::FitOptions{});
  };
  EXPECT_TRUE(has(fit_at(0.01, 1e4).warnings, "outside the hard-disk limit"));
  EXPECT_FALSE(has(fit_at(0.05, 1e4).warnings, "outside the hard-disk limit"));
  EXPECT_FALSE(has(fit_at(0.01, 1e6).warnings, "outside the hard-disk limit"));
}

TEST(ModelOptions, TheModelWithMostRunsIsTakenAndTheOthersNamed) {
  std::vector<wa::CosineDigest> runs(5);
  for (std::size_t i = 0; i < runs.size(); ++i) runs[i].id = std::to_string(i).insert(0, 1, 'r');
  const std::string soft = wa::model_options({{"C", 1e4}, {"alpha", 1.5}, {"phi", 0.7}, {"force_amplitude", 0.1}}).dump();
  const std::string hard = wa::model_options({{"C", 1e6}, {"alpha", 1.5}, {"phi", 0.7}}).dump();
  EXPECT_EQ(soft, nlohmann::json({{"C", 1e4}, {"alpha", 1.5}}).dump());  // the point and the drive are not the model
  const auto model_of = [&](const wa::CosineDigest& d) { return d.id == "r1" || d.id == "r3" ? hard : soft; };
  const wa::ModelChoice m = wa::choose_model(runs, model_of, 0.05);
  ASSERT_EQ(m.runs.size(), 3u);
  EXPECT_EQ(m.runs[0].id, "r0");
  EXPECT_EQ(m.runs[1].id, "r2");
  EXPECT_EQ(m.model["C"], 1e4);
  EXPECT_TRUE(has(m.warnings, "2 cosine runs of 1 other models left out")) << m.warnings.size();
  EXPECT_FALSE(has(m.warnings, "hard-disk"));
  // at eps 0.01 the soft model is outside the hard-disk limit; alone, nothing is left out
  const wa::ModelChoice one = wa::choose_model({runs[0], runs[2]}, model_of, 0.01);
  EXPECT_EQ(one.runs.size(), 2u);
  EXPECT_FALSE(has(one.warnings, "left out"));
  EXPECT_TRUE(has(one.warnings, "outside the hard-disk limit"));
  // shear runs beside: only those of the model
  wa::RunDigest shear;
  shear.protocol = nlohmann::json{{"C", 1e4}, {"alpha", 1.5}, {"strain", 10.0}}.dump();
  EXPECT_TRUE(wa::same_model(shear, m.model));
  shear.protocol = nlohmann::json{{"C", 1e6}, {"alpha", 1.5}, {"strain", 10.0}}.dump();
  EXPECT_FALSE(wa::same_model(shear, m.model));
}
