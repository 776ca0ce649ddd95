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

TEST(ShearBands, ProbabilityIsTheMeanRejectedFractionAcrossRuns) {
  // phi = 0.52: fractions 0.5, 1.0 at 0.02 and 0.75, 0.75 at 0.05; phi = 0.83: 0 and 0.25 at 0.02.
  const std::vector<wa::RunDigest> runs = {run(0.52, 0.02, 1, 5, 5), run(0.52, 0.02, 2, 0, 10),
                                           run(0.52, 0.05, 1, 1, 3), run(0.52, 0.05, 2, 1, 3),
                                           run(0.83, 0.02, 1, 8, 0), run(0.83, 0.02, 2, 6, 2)};
  const json doc = wa::to_json(wa::shear_bands(runs, {}));
  EXPECT_EQ(doc["schema_version"], 1);
  ASSERT_EQ(doc["points"].size(), 2u);
  const json& low = doc["points"][0];
  EXPECT_EQ(low["phi"], 0.52);
  const std::vector<double> f = {0.5, 1.0, 0.75, 0.75};
  const double m = (0.5 + 1.0 + 0.75 + 0.75) / 4;
  double ss = 0;
  for (double x : f) ss += (x - m) * (x - m);
  EXPECT_NEAR(low["probability"].get<double>(), m, 1e-12);
  EXPECT_NEAR(low["probability_err"].get<double>(), std::sqrt(ss / 3 / 4), 1e-12);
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
