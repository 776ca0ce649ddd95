// fit_point end to end on synthetic results: the Fit document's fields, the counts, the errors for too little
// data, the theory outside its domain, the coverage of sigma_a's error bar, and the speed the daemon needs.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "synthetic.h"
#include "wetgran/analysis.h"

namespace wa = wetgran::analysis;
using nlohmann::json;

namespace {

const std::vector<double> kPointRates = {0.02, 0.05, 0.1, 0.2};

// What the test built, to compare the document with.
struct Truth {
  std::map<double, std::vector<double>> run_means_xy;  // per rate, runs with accepted snapshots
  std::map<double, long> accepted, rejected;
  std::map<double, std::vector<double>> rejected_fractions;  // per rate, ok runs
};

// 4 rates x 4 seeds of 8 snapshots from the paper's flow curve with noise; snapshot 3 of odd seeds is
// banded; one extra run at 0.05 is banded throughout; one run at 0.1 failed.
std::vector<wa::RunDigest> synthetic_point(Truth& truth, double phi = 0.78) {
  std::mt19937_64 rng(11);
  std::normal_distribution<double> run_noise(0.0, 0.002), snap_noise(0.0, 0.004);
  const synth::FlowLaw law;
  std::vector<wa::RunDigest> out;
  for (double gd : kPointRates) {
    for (std::uint64_t seed = 1; seed <= 4; ++seed) {
      synth::RunParams p;
      p.phi = phi;
      p.shear_rate = gd;
      p.seed = seed;
      p.cpu_seconds = 20 + seed;
      p.nu_measured = 1.8 + 0.01 * seed;
      const synth::Sigma m = law.at(gd);
      const double offset = run_noise(rng);
      std::vector<json> snaps;
      double sum = 0;
      int acc = 0;
      for (int k = 0; k < 8; ++k) {
        const bool band = k == 3 && seed % 2 == 1;
        synth::Sigma s = m;
        const double noise = snap_noise(rng);
        s.xx += offset + noise, s.xy += offset + noise, s.yx += offset + noise, s.yy += offset + noise;
        if (band) s.xy *= 0.3;  // anomalously low stress in a band: must not enter the mean
        snaps.push_back(synth::snapshot(4 + k, band ? synth::banded_profile(gd, 20) : synth::ideal_profile(gd, 20), s));
        if (!band) sum += s.xy, ++acc;
      }
      truth.run_means_xy[gd].push_back(sum / acc);
      truth.accepted[gd] += acc;
      truth.rejected[gd] += 8 - acc;
      truth.rejected_fractions[gd].push_back((8.0 - acc) / 8);
      out.push_back(
          wa::digest_run(synth::result(p, snaps), {}, "gd" + std::to_string(gd) + "-s" + std::to_string(seed)));
    }
  }
  synth::RunParams banded;
  banded.phi = phi;
  banded.shear_rate = 0.05;
  banded.seed = 5;
  banded.snapshots_asked = 8;  // the protocol of the other runs: its 6 snapshots are what it recorded
  std::vector<json> snaps(6, synth::snapshot(4, synth::banded_profile(0.05, 20), {0.1, 0.01, 0.01, 0.1}));
  out.push_back(wa::digest_run(synth::result(banded, snaps), {}, "banded"));
  truth.rejected[0.05] += 6;
  truth.rejected_fractions[0.05].push_back(1.0);
  synth::RunParams failed = banded;
  failed.shear_rate = 0.1;
  failed.status = "failed";
  out.push_back(wa::digest_run(synth::result(failed, {}), {}, "failed"));
  return out;
}

}  // namespace

TEST(FitPoint, DocumentHasTheSpecFields) {
  Truth truth;
  const json doc = wa::to_json(wa::fit_point(synthetic_point(truth), {}));
  EXPECT_EQ(doc["schema_version"], 1);
  EXPECT_TRUE(doc["units"].is_object());
  for (const char* c : {"xx", "yy", "xy", "yx"}) {
    const json& f = doc["components"][c];
    for (const char* k : {"a", "a_err", "b", "b_err", "chi2_dof"}) EXPECT_TRUE(f[k].is_number()) << c << "." << k;
    ASSERT_EQ(f["points"].size(), kPointRates.size()) << c;
    for (const json& p : f["points"])
      for (const char* k : {"shear_rate", "mean", "stderr", "runs", "accepted", "rejected"})
        EXPECT_TRUE(p[k].is_number()) << c << ".points." << k;
    EXPECT_TRUE(f["herschel_bulkley"].is_object());
  }
  EXPECT_TRUE(doc["sigma_a"].is_number());
  EXPECT_TRUE(doc["sigma_a_err"].is_number());
  for (const char* k : {"nu", "sigma_a_pred", "ratio_na", "ratio_na_err", "ratio_phi", "ratio_phi_err", "nu_measured"})
    EXPECT_TRUE(doc["theory"][k].is_number()) << "theory." << k;
  EXPECT_TRUE(doc["shear_band_probability"].is_number());
  ASSERT_TRUE(doc["error_vs_cpu"]["points"].is_array());
  ASSERT_FALSE(doc["error_vs_cpu"]["points"].empty());
  for (const json& p : doc["error_vs_cpu"]["points"]) {
    EXPECT_TRUE(p["cpu_seconds"].is_number());
    EXPECT_TRUE(p["sigma_a_err"].is_number());
  }
  EXPECT_TRUE(doc["error_vs_cpu"]["cpu_seconds_to_5pct"].is_number());
  EXPECT_TRUE(doc["error_vs_cpu"]["cpu_seconds_to_1pct"].is_number());
  EXPECT_EQ(doc["filter"]["profiles"], "instantaneous");
}

TEST(FitPoint, PointsAreMeansOverRunsWithCountsOfEverySnapshot) {
  Truth truth;
  const json doc = wa::to_json(wa::fit_point(synthetic_point(truth), {}));
  for (const json& p : doc["components"]["xy"]["points"]) {
    const double gd = p["shear_rate"];
    const auto& runs = truth.run_means_xy.at(gd);
    EXPECT_EQ(p["runs"], runs.size()) << gd;
    EXPECT_NEAR(p["mean"].get<double>(), synth::mean(runs), 1e-12) << gd;
    EXPECT_NEAR(p["stderr"].get<double>(), synth::stderr_of(runs), 1e-12) << gd;
    EXPECT_EQ(p["accepted"], truth.accepted.at(gd)) << gd;
    EXPECT_EQ(p["rejected"], truth.rejected.at(gd)) << gd;
    EXPECT_EQ(p["runs_without_accepted"], gd == 0.05 ? 1 : 0) << gd;
  }
  EXPECT_EQ(doc["runs"]["total"], 18);
  EXPECT_EQ(doc["runs"]["failed"], 1);
  EXPECT_EQ(doc["runs"]["without_accepted"], 1);
  EXPECT_EQ(doc["runs"]["used"], 16);
  EXPECT_EQ(doc["run_ids"].size(), 16u);
  // The shear-band probability: the rates' mean fractions with equal weights (docs/analysis.md).
  double sum = 0, var = 0;
  for (const auto& [gd, fractions] : truth.rejected_fractions) {
    sum += synth::mean(fractions);
    var += std::pow(synth::stderr_of(fractions), 2);
  }
  const double rates = static_cast<double>(truth.rejected_fractions.size());
  EXPECT_NEAR(doc["shear_band_probability"].get<double>(), sum / rates, 1e-12);
  EXPECT_NEAR(doc["shear_band_probability_err"].get<double>(), std::sqrt(var) / rates, 1e-12);
  EXPECT_FALSE(doc["warnings"].empty());
}

TEST(FitPoint, SigmaAIsTheXyOffsetAndRecoversTheTruth) {
  Truth truth;
  const json doc = wa::to_json(wa::fit_point(synthetic_point(truth), {}));
  EXPECT_EQ(doc["sigma_a"], doc["components"]["xy"]["a"]);
  EXPECT_EQ(doc["sigma_a_err"], doc["components"]["xy"]["a_err"]);
  const double a = doc["sigma_a"], err = doc["sigma_a_err"];
  EXPECT_LT(std::abs(a - 0.09), 3 * err);
  EXPECT_LT(std::abs(doc["components"]["xx"]["a"].get<double>() - 0.095),
            3 * doc["components"]["xx"]["a_err"].get<double>());
  EXPECT_LT(std::abs(doc["components"]["yy"]["b"].get<double>() - 27),
            3 * doc["components"]["yy"]["b_err"].get<double>());
  const json& boot = doc["sigma_a_bootstrap"];
  EXPECT_EQ(boot["replicas"], 200);
  EXPECT_LT(boot["ci68"][0].get<double>(), a);
  EXPECT_GT(boot["ci68"][1].get<double>(), a);
  EXPECT_LT(boot["ci95"][0].get<double>(), boot["ci68"][0].get<double>());
  // The last error-vs-CPU point is the full fit.
  const json& last = doc["error_vs_cpu"]["points"].back();
  EXPECT_EQ(last["runs_per_rate"], 5);  // the banded fifth seed at 0.05 costs time but adds no value
  EXPECT_DOUBLE_EQ(last["sigma_a_err"].get<double>(), err);
  EXPECT_DOUBLE_EQ(last["cpu_seconds"].get<double>(), doc["error_vs_cpu"]["cpu_seconds_spent"].get<double>());
}

TEST(FitPoint, TheoryNextToTheMeasuredNu) {
  Truth truth;
  const json doc = wa::to_json(wa::fit_point(synthetic_point(truth), {}));
  const json& t = doc["theory"];
  EXPECT_TRUE(t["defined"].get<bool>());
  EXPECT_NEAR(t["nu"].get<double>(), 1.953, 5e-4);
  const double n_a = 194.0 / 400;
  EXPECT_NEAR(t["sigma_a_pred"].get<double>(), n_a * t["nu"].get<double>() * 0.05, 1e-12);
  EXPECT_NEAR(t["ratio_na"].get<double>(), doc["sigma_a"].get<double>() / t["sigma_a_pred"].get<double>(), 1e-12);
  EXPECT_NEAR(t["ratio_phi_err"].get<double>(),
              doc["sigma_a_err"].get<double>() / (0.78 * t["nu"].get<double>() * 0.05), 1e-12);
  EXPECT_TRUE(t["nu_measured"].is_number());
}

// nu measured grows with the shear rate like sigma_xy; the theory's nu is the gd -> 0 limit, so the
// document extrapolates it the same way as sigma_a instead of averaging over rates.
TEST(FitPoint, MeasuredNuIsExtrapolatedToZeroShearRate) {
  std::mt19937_64 rng(17);
  std::normal_distribution<double> g(0.0, 0.02);
  auto runs = synth::noisy_digests({}, kPointRates, 6, 0.002, rng);
  for (auto& d : runs) d.nu_measured = 1.95 + 200 * d.shear_rate * d.shear_rate + g(rng);
  const json t = wa::to_json(wa::fit_point(runs, {}))["theory"];
  const double nu = t["nu_measured"], err = t["nu_measured_err"];
  EXPECT_GT(err, 0);
  EXPECT_LT(std::abs(nu - 1.95), 3 * err);
  double plain = 0;
  for (const auto& d : runs) plain += d.nu_measured / runs.size();
  EXPECT_GT(plain - nu, 10 * err);  // the average over rates would be far off
}

TEST(FitPoint, TheoryOutsideItsDomainIsSaidNotNaN) {
  Truth truth;
  const json doc = wa::to_json(wa::fit_point(synthetic_point(truth, 0.86), {}));
  EXPECT_FALSE(doc["theory"]["defined"].get<bool>());
  EXPECT_NE(doc["theory"]["reason"].get<std::string>().find("phi_rcp"), std::string::npos);
  EXPECT_TRUE(doc["theory"]["nu"].is_null());
  EXPECT_TRUE(doc["sigma_a"].is_number());
  const std::string text = doc.dump();
  EXPECT_EQ(text.find("NaN"), std::string::npos);
  EXPECT_EQ(text.find("nan"), std::string::npos);
}

TEST(FitPoint, TooFewShearRatesIsAClearError) {
  std::mt19937_64 rng(1);
  const auto runs = synth::noisy_digests({}, {0.05, 0.1}, 5, 0.002, rng);
  try {
    wa::fit_point(runs, {});
    FAIL() << "fitted two shear rates";
  } catch (const wa::InsufficientDataError& e) {
    EXPECT_NE(std::string(e.what()).find("too few shear rates"), std::string::npos) << e.what();
  }
  EXPECT_THROW(wa::fit_point({}, {}), wa::InsufficientDataError);
}

TEST(FitPoint, TooFewRunsAtARateIsAClearErrorUnlessSkipped) {
  std::mt19937_64 rng(1);
  auto runs = synth::noisy_digests({}, {0.02, 0.05, 0.1}, 5, 0.002, rng);
  const auto lonely = synth::noisy_digests({}, {0.2}, 1, 0.002, rng);
  runs.insert(runs.end(), lonely.begin(), lonely.end());
  try {
    wa::fit_point(runs, {});
    FAIL() << "fitted a rate with one run";
  } catch (const wa::InsufficientDataError& e) {
    EXPECT_NE(std::string(e.what()).find("shear rate 0.2: fewer than 2 runs"), std::string::npos) << e.what();
    EXPECT_TRUE(e.sparse_rates());  // skipping the sparse rate leaves three: a fit
  }
  wa::FitOptions skip;
  skip.skip_sparse_rates = true;
  const json doc = wa::to_json(wa::fit_point(runs, skip));
  EXPECT_EQ(doc["components"]["xy"]["points"].size(), 3u);
  EXPECT_EQ(doc["shear_rate_window"]["max"], 0.1);
  EXPECT_FALSE(doc["shear_rates"].back()["fitted"].get<bool>());
  EXPECT_FALSE(doc["warnings"].empty());
}

// Skipping the sparse rates cannot help when fewer than three rates would remain: the error is then the
// missing shear rates (not flagged as sparse, so no front end suggests skip_sparse), naming the sparse ones too.
TEST(FitPoint, TooFewRunsWhereSkippingCannotHelpIsTooFewShearRates) {
  std::mt19937_64 rng(1);
  auto runs = synth::noisy_digests({}, {0.05, 0.1}, 5, 0.002, rng);
  const auto lonely = synth::noisy_digests({}, {0.2}, 1, 0.002, rng);
  runs.insert(runs.end(), lonely.begin(), lonely.end());
  try {
    wa::fit_point(runs, {});
    FAIL() << "fitted two shear rates";
  } catch (const wa::InsufficientDataError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("too few shear rates: ", 0), 0u) << what;
    EXPECT_NE(what.find("shear rate 0.2: fewer than 2 runs"), std::string::npos) << what;
    EXPECT_FALSE(e.sparse_rates()) << what;
  }
  wa::FitOptions skip;
  skip.skip_sparse_rates = true;
  EXPECT_THROW(wa::fit_point(runs, skip), wa::InsufficientDataError);
}

TEST(FitPoint, ShearRateWindowRestrictsTheFit) {
  std::mt19937_64 rng(5);
  const auto runs = synth::noisy_digests({}, {0.01, 0.02, 0.05, 0.1, 0.2}, 4, 0.002, rng);
  wa::FitOptions opt;
  opt.shear_rate_max = 0.1;
  const json doc = wa::to_json(wa::fit_point(runs, opt));
  EXPECT_EQ(doc["components"]["xy"]["points"].size(), 4u);
  EXPECT_EQ(doc["shear_rate_window"]["min"], 0.01);
  EXPECT_EQ(doc["shear_rate_window"]["max"], 0.1);
}

TEST(FitPoint, RefusesMixedPointsAndForeignFilters) {
  std::mt19937_64 rng(1);
  auto runs = synth::noisy_digests({}, {0.02, 0.05, 0.1}, 3, 0.002, rng);
  auto other = synth::noisy_digests({}, {0.02}, 1, 0.002, rng, 0.7);
  auto mixed = runs;
  mixed.push_back(other.front());
  EXPECT_THROW(wa::fit_point(mixed, {}), std::invalid_argument);
  wa::FitOptions foreign;  // the digests use the default mode; ask for the other one
  foreign.filter.mode =
      foreign.filter.mode == wa::FilterMode::Local ? wa::FilterMode::Amplitude : wa::FilterMode::Local;
  try {
    wa::fit_point(runs, foreign);
    FAIL() << "fitted digests of one filter mode as the other";
  } catch (const wa::InsufficientDataError&) {
    FAIL() << "a filter mismatch is not a lack of data";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("filter"), std::string::npos);
  }
}

// The whole pipeline, with standard errors estimated from 20 runs per rate as in the paper: the 1-sigma
// interval of sigma_a covers the truth in ~68 % of replicas. With estimated weights the expectation is
// slightly below 68.3 % (Student t with 19 dof: 67.0 %); 1000 replicas give a binomial sd of 1.5 %.
TEST(FitPoint, SigmaAErrorCovers68PercentOverReplicas) {
  std::mt19937_64 rng(20150622);
  wa::FitOptions opt;
  opt.bootstrap_replicas = 0;
  const int replicas = 1000;
  int covered = 0;
  for (int r = 0; r < replicas; ++r) {
    const json doc =
        wa::to_json(wa::fit_point(synth::noisy_digests({}, {0.02, 0.05, 0.1, 0.2}, 20, 0.003, rng), opt));
    covered += std::abs(doc["sigma_a"].get<double>() - 0.09) <= doc["sigma_a_err"].get<double>();
  }
  EXPECT_NEAR(covered / double(replicas), 0.675, 0.045);
}

// Speed of fit_point is measured by the daemon's benchmark (wgbench_api), not by a timed unit test.

TEST(FitPoint, WorksFromStoredDigestJson) {
  Truth truth;
  const auto runs = synthetic_point(truth);
  std::vector<wa::RunDigest> reread;
  for (const auto& d : runs) reread.push_back(wa::digest_from_json(json::parse(wa::to_json(d).dump())));
  EXPECT_EQ(wa::to_json(wa::fit_point(runs, {})).dump(), wa::to_json(wa::fit_point(reread, {})).dump());
}
