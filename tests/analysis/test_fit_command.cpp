// `wgsim fit` as a user runs it: files in, one JSON document out, exit codes 0 / 1 / 2.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <string>
#include <tuple>
#include <vector>

#include "wetgran/run/run_spec.h"
#include "fit_command.h"
#include "synthetic.h"
#include "wetgran/report/format.h"

using nlohmann::json;
namespace fs = std::filesystem;

namespace {

class FitCommand : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("wetgran-fit-test-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Three seeds at each rate of one (phi, eps, L), four snapshots each, on the paper's sigma_xy curve.
  // banded_gd: at that rate, seed 1's profiles are flat (v_y = 0 in every stripe: a shear band).
  std::vector<std::string> write_point(double phi, const std::vector<double>& rates, double banded_gd = -1) {
    std::mt19937_64 rng(static_cast<std::uint64_t>(phi * 1000));
    std::normal_distribution<double> g(0.0, 0.003);
    const synth::FlowLaw law;
    std::vector<std::string> files;
    for (double gd : rates)
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        synth::RunParams p;
        p.phi = phi;
        p.shear_rate = gd;
        p.seed = seed;
        std::vector<json> snaps;
        for (int k = 0; k < 4; ++k) {
          synth::Sigma s = law.at(gd);
          s.xx += g(rng), s.xy += g(rng), s.yx += g(rng), s.yy += g(rng);
          auto v = synth::ideal_profile(gd, p.L);
          if (gd == banded_gd && seed == 1) v.fill(0.0);
          snaps.push_back(synth::snapshot(4 + k, v, s, true, v, s));
        }
        const std::string path =
            (dir_ / ("phi" + std::to_string(phi) + "-gd" + std::to_string(gd) + "-s" + std::to_string(seed) + ".json"))
                .string();
        std::ofstream(path) << synth::result(p, snaps).dump();
        files.push_back(path);
      }
    return files;
  }

  struct Outcome {
    int rc;
    std::string out, err;
  };
  Outcome run(std::vector<std::string> args) {
    args.insert(args.begin(), "fit");
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    ::testing::internal::CaptureStdout();
    ::testing::internal::CaptureStderr();
    const int rc = wgsim_fit_main(static_cast<int>(argv.size()), argv.data());
    Outcome o{rc, ::testing::internal::GetCapturedStdout(), ::testing::internal::GetCapturedStderr()};
    return o;
  }

  fs::path dir_;
};

}  // namespace

TEST_F(FitCommand, FitsOnePointToOneDocument) {
  auto args = write_point(0.78, {0.02, 0.05, 0.1});
  args.push_back("--table");
  const auto o = run(args);
  ASSERT_EQ(o.rc, 0) << o.err;
  const json doc = json::parse(o.out);
  ASSERT_TRUE(doc.is_object());
  EXPECT_EQ(doc["phi"], 0.78);
  EXPECT_EQ(doc["runs"]["used"], 9);
  EXPECT_GT(doc["sigma_a"].get<double>(), 0);
  EXPECT_NE(o.err.find("sigma_a ="), std::string::npos) << o.err;  // the table goes to stderr
  // The fit report of wgclient: value ± error rounded to the error's two digits, with units.
  EXPECT_EQ(o.err.find("+-"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("sigma_a = a_xy = " +
                       wetgran::report::value_err(doc["sigma_a"].get<double>(), doc["sigma_a_err"].get<double>()) +
                       " F_c/D"),
            std::string::npos)
      << o.err;
  EXPECT_NE(o.err.find("SHEAR_RATE [1/tau]"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("runs: 9 used of 9"), std::string::npos) << o.err;
  // Provenance: the program that computed the fit, and the engine versions of the runs it used.
  EXPECT_EQ(doc["provenance"]["engine_version"], wetgran::kEngineVersion);
  EXPECT_TRUE(doc["provenance"]["build"].contains("commit"));
  EXPECT_EQ(doc["provenance"]["computed_at"].get<std::string>().size(), 20u);  // 2026-12-16T17:40:05Z
  EXPECT_EQ(doc["engine_versions"], json::array({"test"}));  // the synthetic results' engine_version
}

// --stress: the stress runs' flow curve per point, the shear runs of the point fitted beside it; plain wgsim fit
// refuses a stress run naming its protocol.
TEST_F(FitCommand, StressFlowCurveWithTheShearFitBesideIt) {
  auto args = write_point(0.78, {0.02, 0.05, 0.1});
  const synth::RunParams shear;
  std::vector<std::string> stress_files;
  for (const auto& [stress, arrested, rate] : {std::tuple{0.05, true, 0.0}, {0.2, false, 0.08}}) {
    const json params = {{"protocol", "stress"}, {"phi", shear.phi}, {"eps", shear.eps}, {"L", shear.L},
                         {"seed", 1},            {"stress", stress}, {"stress_start", "none"}, {"ramp_time", 0.0},
                         {"time", 100.0},        {"arrest_window", 20.0}};
    const json summary = {{"arrest", {{"arrested", arrested}, {"time", arrested ? json(12.5) : json(nullptr)}}},
                          {"shear_rate_mean", rate}};
    const std::string path = (dir_ / ("stress" + std::to_string(stress) + ".json")).string();
    std::ofstream(path) << json{{"status", "ok"}, {"params", params}, {"summary", summary}}.dump();
    stress_files.push_back(path);
  }
  auto with = args;
  with.insert(with.end(), stress_files.begin(), stress_files.end());
  with.push_back("--stress");
  with.push_back("--table");
  const auto o = run(with);
  ASSERT_EQ(o.rc, 0) << o.err;
  const json doc = json::parse(o.out);
  ASSERT_EQ(doc["points"].size(), 1u);
  const json& p = doc["points"][0];
  EXPECT_EQ(p["sigma_y"]["below"], 0.05);
  EXPECT_EQ(p["sigma_y"]["above"], 0.2);
  EXPECT_EQ(p["from_rest"][0]["arrested"][0]["time"], 12.5);
  EXPECT_EQ(p["from_rest"][1]["shear_rate"], 0.08);
  ASSERT_TRUE(p["shear_fit"].is_object());
  EXPECT_EQ(p["shear_fit"]["runs"]["used"], 9) << "the shear runs of the point are fitted beside it";
  EXPECT_NE(o.err.find("sigma_y in"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("rate-controlled fit"), std::string::npos) << o.err;
  const auto plain = run(stress_files);
  EXPECT_EQ(plain.rc, 1);
  EXPECT_NE(plain.err.find("wgsim fit --stress"), std::string::npos) << plain.err;
  const auto none = run({args[0], "--stress"});
  EXPECT_EQ(none.rc, 1);
  EXPECT_NE(none.err.find("none of the files is a stress run"), std::string::npos) << none.err;
}

TEST_F(FitCommand, AFailureIsReportedOnceAlsoWithTheTable) {
  auto args = write_point(0.78, {0.02, 0.05});
  args.push_back("--table");
  const auto o = run(args);
  EXPECT_EQ(o.rc, 1);
  std::size_t n = 0;
  for (auto at = o.err.find("too few shear rates"); at != std::string::npos; at = o.err.find("too few shear rates", at + 1))
    ++n;
  EXPECT_EQ(n, 1u) << o.err;
}

TEST_F(FitCommand, SparseRatesHintNamesTheFlag) {
  auto args = write_point(0.78, {0.02, 0.05, 0.1});
  const auto sparse = write_point(0.78, {0.2});
  args.push_back(sparse[0]);  // one run at 0.2: too few for its standard error
  const auto o = run(args);
  EXPECT_EQ(o.rc, 1);
  EXPECT_NE(o.err.find("--skip-sparse"), std::string::npos) << o.err;
  EXPECT_EQ((o.out + o.err).find("skip_sparse_rates"), std::string::npos) << o.out << o.err;
  args.push_back("--skip-sparse");
  EXPECT_EQ(run(args).rc, 0);
}

TEST_F(FitCommand, SeveralPointsGiveAnArrayAndOptionsReachTheFit) {
  auto args = write_point(0.78, {0.02, 0.05, 0.1});
  const auto more = write_point(0.7, {0.02, 0.05, 0.1});
  args.insert(args.end(), more.begin(), more.end());
  for (const char* a : {"--filter", "amplitude", "--threshold", "0.25", "--window", "--bootstrap", "0"})
    args.push_back(a);
  const auto o = run(args);
  ASSERT_EQ(o.rc, 0) << o.err;
  const json docs = json::parse(o.out);
  ASSERT_TRUE(docs.is_array());
  ASSERT_EQ(docs.size(), 2u);
  EXPECT_EQ(docs[0]["phi"], 0.7);
  EXPECT_EQ(docs[0]["filter"]["mode"], "amplitude");
  EXPECT_EQ(docs[0]["filter"]["threshold"], 0.25);
  EXPECT_EQ(docs[0]["filter"]["profiles"], "window");
  EXPECT_TRUE(docs[0]["sigma_a_bootstrap"].is_null());
}

TEST_F(FitCommand, TooFewRatesExitsOneWithTheReason) {
  const auto o = run(write_point(0.78, {0.02, 0.05}));
  EXPECT_EQ(o.rc, 1);
  EXPECT_NE(o.err.find("too few shear rates"), std::string::npos) << o.err;
  EXPECT_TRUE(json::parse(o.out).contains("error"));
}

TEST_F(FitCommand, UnreadableFileExitsOne) {
  const std::string bad = (dir_ / "bad.json").string();
  std::ofstream(bad) << "{not json";
  const auto o = run({bad});
  EXPECT_EQ(o.rc, 1);
  EXPECT_NE(o.err.find("bad.json: not JSON"), std::string::npos) << o.err;
}

TEST_F(FitCommand, BadUsageIsOneLineAndExitTwo) {
  const auto files = write_point(0.78, {0.02});
  for (const auto& args : std::vector<std::vector<std::string>>{{},
                                                                {files[0], "--filter", "median"},
                                                                {files[0], "--threshold", "-1"},
                                                                {files[0], "--bootstrap", "many"},
                                                                {(dir_ / "missing.json").string()},
                                                                {files[0], "--frobnicate"},
                                                                {files[0], "--tabel"}}) {
    const auto o = run(args);
    EXPECT_EQ(o.rc, 2) << (args.empty() ? "(no args)" : args.back());
    EXPECT_EQ(std::count(o.err.begin(), o.err.end(), '\n'), 1) << o.err;
    EXPECT_TRUE(o.out.empty());
  }
  const auto o = run({files[0], "--tabel"});
  EXPECT_NE(o.err.find("wgsim fit: unknown option --tabel; did you mean --table?"), std::string::npos) << o.err;
}

TEST_F(FitCommand, BandsGivesTheRejectedFractionPerRateWithoutAFit) {
  // Two rates only: too few for a fit, enough for shear-band probabilities.
  auto args = write_point(0.78, {0.02, 0.05}, 0.02);
  args.push_back("--bands");
  const auto o = run(args);
  ASSERT_EQ(o.rc, 0) << o.err;
  const json doc = json::parse(o.out);
  EXPECT_EQ(doc["kind"], "shear_band_probability");
  EXPECT_EQ(doc["filter"]["mode"], "amplitude");
  ASSERT_EQ(doc["points"].size(), 1u);
  const json& rates = doc["points"][0]["by_shear_rate"];
  ASSERT_EQ(rates.size(), 2u);
  EXPECT_EQ(rates[0]["shear_rate"], 0.02);
  EXPECT_EQ(rates[0]["rejected"], 4);  // the banded run's four snapshots
  EXPECT_NEAR(rates[0]["probability"].get<double>(), 1.0 / 3.0, 1e-12);
  EXPECT_EQ(rates[1]["rejected"], 0);
  EXPECT_EQ(doc["points"][0]["rejected"], 4);
}

TEST_F(FitCommand, RunsWithDifferentEngineOptionsAtOnePointArePooledOnlyWithMixOptions) {
  const auto files = write_point(0.78, {0.02, 0.05, 0.1});
  auto fit_of = [&](std::vector<std::string> f) {
    const auto o = run(f);
    EXPECT_EQ(o.rc, 0) << o.err;
    return json::parse(o.out);
  };
  auto warnings_of = [&](const std::vector<std::string>& f) { return fit_of(f)["warnings"].dump(); };
  EXPECT_EQ(warnings_of(files).find("engine options"), std::string::npos);
  // Make the seed-3 runs harder disks: now the point mixes two protocols.
  for (const auto& f : files) {
    if (f.find("-s3.json") == std::string::npos) continue;
    json r = json::parse(std::ifstream(f));
    r["params"]["C"] = 1e5;
    std::ofstream(f) << r.dump();
  }
  // By default the set of the seed-1 and seed-2 runs (6 runs) is fitted and the seed-3 runs are left out.
  const json one_set = fit_of(files);
  EXPECT_EQ(one_set["runs"]["total"], 6) << one_set["runs"].dump();
  EXPECT_EQ(one_set["runs"]["options"]["left_out"], 3);
  EXPECT_EQ(one_set["runs"]["options"]["other_sets"][0]["options"]["C"], 1e5);
  EXPECT_NE(one_set["warnings"].dump().find("3 runs of 1 other sets of protocol options left out"), std::string::npos)
      << one_set["warnings"].dump();
  std::vector<std::string> mixed_args = files;
  mixed_args.push_back("--mix-options");
  const json mixed = fit_of(mixed_args);
  EXPECT_EQ(mixed["runs"]["total"], 9);
  EXPECT_EQ(mixed["runs"]["options"]["mixed"], true);
  const std::string w = mixed["warnings"].dump();
  EXPECT_NE(w.find("differ in their engine options (C: 100000.0"), std::string::npos) << w;
  EXPECT_NE(w.find("pooled into one fit, as mix_options asks"), std::string::npos) << w;
}
