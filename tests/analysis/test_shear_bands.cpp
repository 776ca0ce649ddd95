// Shear-band probability per (phi, eps, L) and per shear rate, with its uncertainty across runs.
#include <gtest/gtest.h>

#include <cmath>

#include "synthetic.h"
#include "wetgran/analysis.h"

namespace wa = wetgran::analysis;
using nlohmann::json;

namespace {

wa::RunDigest run(double phi, double gd, std::uint64_t seed, int accepted, int rejected) {
  synth::RunParams p;
  p.phi = phi;
  p.shear_rate = gd;
  p.seed = seed;
  return synth::digest(p, {}, accepted, rejected);
}

}  // namespace

TEST(ShearBands, ProbabilityIsTheEqualWeightMeanOverRatesOfTheMeanAcrossRuns) {
  // phi = 0.52: fractions 0.5, 1.0 at 0.02 and 0.75, 0.75 at 0.05; phi = 0.83: 0 and 0.25 at 0.02.
  const std::vector<wa::RunDigest> runs = {run(0.52, 0.02, 1, 5, 5), run(0.52, 0.02, 2, 0, 10),
                                           run(0.52, 0.05, 1, 1, 3), run(0.52, 0.05, 2, 1, 3),
                                           run(0.83, 0.02, 1, 8, 0), run(0.83, 0.02, 2, 6, 2)};
  const json doc = wa::to_json(wa::shear_bands(runs, {}));
  EXPECT_EQ(doc["schema_version"], 1);
  ASSERT_EQ(doc["points"].size(), 2u);
  const json& low = doc["points"][0];
  EXPECT_EQ(low["phi"], 0.52);
  // Rates 0.75 +- 0.25 and 0.75 +- 0: the mean of the two, error sqrt(0.25^2 + 0^2) / 2.
  EXPECT_NEAR(low["probability"].get<double>(), 0.75, 1e-12);
  EXPECT_NEAR(low["probability_err"].get<double>(), 0.125, 1e-12);
  EXPECT_TRUE(low["warnings"].empty()) << low["warnings"];
  EXPECT_NEAR(low["pooled_fraction"].get<double>(), 21.0 / 28, 1e-12);
  EXPECT_EQ(low["runs"], 4);
  EXPECT_EQ(low["accepted"], 7);
  EXPECT_EQ(low["rejected"], 21);
  ASSERT_EQ(low["by_shear_rate"].size(), 2u);
  EXPECT_NEAR(low["by_shear_rate"][0]["probability"].get<double>(), 0.75, 1e-12);
  EXPECT_NEAR(low["by_shear_rate"][0]["probability_err"].get<double>(), 0.25, 1e-12);  // sd 0.354 / sqrt 2
  EXPECT_NEAR(low["by_shear_rate"][1]["probability"].get<double>(), 0.75, 1e-12);      // runs of 4 snapshots
  EXPECT_NEAR(low["by_shear_rate"][1]["probability_err"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(low["by_shear_rate"][0]["runs_without_accepted"], 1);
  EXPECT_NEAR(doc["points"][1]["probability"].get<double>(), 0.125, 1e-12);
}

// The point's probability must not depend on how many runs each rate got: 12 runs at 0.05 with fraction 0.75
// and 3 runs at 0.2 with fraction 0 give 0.375 (a mean over runs would give 0.6), with a warning naming the
// uneven design; the per-rate values stay as they are.
TEST(ShearBands, UnevenlySampledRatesWeighEquallyWithAWarning) {
  std::vector<wa::RunDigest> runs;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) runs.push_back(run(0.75, 0.05, seed, 1, 3));
  for (std::uint64_t seed = 1; seed <= 3; ++seed) runs.push_back(run(0.75, 0.2, seed, seed == 1 ? 3 : 4, seed == 1 ? 1 : 0));
  const json doc = wa::to_json(wa::shear_bands(runs, {}));
  const json& p = doc["points"][0];
  const double rare = 0.25 / 3, rare_err = std::sqrt((2 * rare * rare + (0.25 - rare) * (0.25 - rare)) / 2 / 3);
  EXPECT_NEAR(p["probability"].get<double>(), (0.75 + rare) / 2, 1e-12);
  EXPECT_NEAR(p["probability_err"].get<double>(), rare_err / 2, 1e-12);  // the 0.05 runs all agree: error 0
  EXPECT_NEAR(p["by_shear_rate"][0]["probability"].get<double>(), 0.75, 1e-12);
  EXPECT_NEAR(p["by_shear_rate"][1]["probability"].get<double>(), rare, 1e-12);
  ASSERT_EQ(p["warnings"].size(), 1u) << p;
  const std::string w = p["warnings"][0];
  EXPECT_NE(w.find("unevenly sampled (12 runs at shear rate 0.05, 3 runs at shear rate 0.2)"), std::string::npos) << w;
  // The same design evenly sampled (3 runs each) gives no warning.
  runs.erase(runs.begin() + 3, runs.begin() + 12);
  EXPECT_TRUE(wa::to_json(wa::shear_bands(runs, {}))["points"][0]["warnings"].empty());
}

TEST(ShearBands, SingleRunHasNoErrorAndFailedRunsAreCounted) {
  auto failed = run(0.7, 0.1, 2, 0, 0);
  failed.status = "failed";
  const json doc = wa::to_json(wa::shear_bands({run(0.7, 0.1, 1, 3, 1), failed}, {}));
  const json& p = doc["points"][0];
  EXPECT_NEAR(p["probability"].get<double>(), 0.25, 1e-12);
  EXPECT_TRUE(p["probability_err"].is_null());
  EXPECT_EQ(p["runs"], 1);
  EXPECT_EQ(p["runs_failed"], 1);
}

TEST(ShearBands, RefusesDigestsOfAnotherFilter) {
  wa::FilterOptions other;  // the digests below use the default mode; ask for the other one
  other.mode = other.mode == wa::FilterMode::Local ? wa::FilterMode::Amplitude : wa::FilterMode::Local;
  EXPECT_THROW(wa::shear_bands({run(0.7, 0.1, 1, 3, 1)}, other), std::invalid_argument);
}

// From result JSON through the filter: three banded snapshots out of ten give 0.3.
TEST(ShearBands, CountsWhatTheFilterRejects) {
  synth::RunParams p;
  p.shear_rate = 0.02;
  std::vector<json> snaps;
  for (int k = 0; k < 10; ++k)
    snaps.push_back(
        synth::snapshot(4 + k, k < 3 ? synth::banded_profile(0.02, 20) : synth::ideal_profile(0.02, 20), {}));
  const auto d = wa::digest_run(synth::result(p, snaps), {}, "r");
  const json doc = wa::to_json(wa::shear_bands({d}, {}));
  EXPECT_NEAR(doc["points"][0]["probability"].get<double>(), 0.3, 1e-12);
}
