// wgclient sweep --protocol stress and wgclient yield against a real daemon: stress sweeps (held from rest
// and after a flowing start, below and above the flow stress) and shear runs of the same point; yield prints
// sigma_y and sigma_a_stress with their brackets, their ratio and the rate-controlled sigma_a from GET
// /v1/stress-flow (--json: the daemon's document), a point without stress runs exits 4 with a hint, and bad
// options exit 2 naming the option.
#include <gtest/gtest.h>

#include "cli_harness.h"
#include "wetgran/report/format.h"

using wgtest::cat;
using wgtest::has;
using wgtest::run_cli;

namespace {

// Two seeds held at 0.02 (they arrest) and 0.3 (they flow) from rest (L = 10, 60 tau: ~0.2 s each).
const std::vector<std::string> kRest = {"--protocol", "stress", "--phi", "0.8", "--eps", "0.05", "--L", "10",
                                        "--stress", "0.02,0.3", "--time", "60", "--time-skip", "20",
                                        "--snapshots", "5", "--arrest-window", "10", "--seeds", "2"};
// The same held after a flowing start at 0.4 lowered within 10 tau.
const std::vector<std::string> kAfterFlow = cat(kRest, {"--stress-start", "0.4", "--ramp-time", "10"});
// Shear runs of the point: the rate-controlled fit beside the thresholds.
const std::vector<std::string> kShear = {"--phi", "0.8", "--eps", "0.05", "--L", "10", "--shear-rate", "0.05,0.1,0.2",
                                         "--strain", "2", "--strain-skip", "0.5", "--snapshots", "10", "--seeds", "3"};

}  // namespace

TEST(CliYield, StressSweepsAndTheirThresholdsBesideTheRateControlledSigmaA) {
  wgtest::TempDir dir;
  wgtest::Daemon daemon(dir);
  auto cli = [&](const std::vector<std::string>& args) { return run_cli(cat({"--server", daemon.url()}, args), {}, 120); };
  const std::vector<std::string> point = {"--phi", "0.8", "--eps", "0.05", "--L", "10"};

  auto r = cli(cat({"yield"}, point));
  EXPECT_EQ(r.code, 4) << r.all();
  EXPECT_TRUE(has(r.err, "sweep --protocol stress")) << r.all();

  r = cli(cat({"--json", "sweep", "--wait"}, kRest));
  ASSERT_EQ(r.code, 0) << r.all();
  r = cli(cat({"--json", "list", "--protocol", "stress"}, point));
  ASSERT_EQ(r.code, 0) << r.all();
  const auto runs = r.json();  // the run records
  ASSERT_EQ(runs.size(), 4u) << r.out;
  for (const auto& run : runs) {
    EXPECT_EQ(run["params"]["protocol"], "stress") << run.dump();
    EXPECT_EQ(run["state"], "done") << run.dump();
  }
  // From rest only: sigma_y bracketed, sigma_a_stress not, so no ratio.
  r = cli(cat({"yield"}, point));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.out, "sigma_y (held from rest)")) << r.out;
  EXPECT_TRUE(has(r.out, "(0.02, 0.3]")) << r.out;
  EXPECT_TRUE(has(r.out, "(?, ?]")) << r.out;
  EXPECT_TRUE(has(r.out, "warning: sigma_a_stress is not bracketed")) << r.out;
  EXPECT_TRUE(has(r.out, "no shear runs")) << r.out;

  ASSERT_EQ(cli(cat({"sweep", "--wait"}, kAfterFlow)).code, 0);
  ASSERT_EQ(cli(cat({"sweep", "--wait"}, kShear)).code, 0);
  r = cli(cat({"--json", "yield"}, point));
  ASSERT_EQ(r.code, 0) << r.all();
  const auto doc = r.json();
  EXPECT_EQ(doc["sigma_a_stress"]["below"], 0.02) << r.out;
  EXPECT_EQ(doc["sigma_a_stress"]["above"], 0.3) << r.out;
  EXPECT_EQ(doc["ratio"], 1.0) << r.out;
  ASSERT_TRUE(doc["shear_fit"]["sigma_a"].is_number()) << r.out;

  r = cli(cat({"yield"}, point));
  ASSERT_EQ(r.code, 0) << r.all();
  for (const char* text : {"value [F_c/D]", "bracket [F_c/D]", "sigma_a_stress (held after flow)", "0.16 ± 0.14",
                           "sigma_y / sigma_a_stress", "sigma_a (rate-controlled fit)", "9 shear runs"})
    EXPECT_TRUE(has(r.out, text)) << text << " in\n" << r.out;
  const std::string sigma_a =
      wetgran::report::value_err(doc["shear_fit"]["sigma_a"], doc["shear_fit"].value("sigma_a_err", nlohmann::json()));
  EXPECT_TRUE(has(r.out, sigma_a)) << sigma_a << " in\n" << r.out;
  for (const auto& w : doc["warnings"]) EXPECT_TRUE(has(r.out, w.get<std::string>())) << w << " in\n" << r.out;

  // Another point has no stress runs; the run filters reach the daemon.
  EXPECT_EQ(cli({"yield", "--phi", "0.8", "--eps", "0.05", "--L", "12"}).code, 4);
  r = cli(cat({"--json", "yield", "--ramp-time", "10"}, point));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(r.json()["from_rest"].empty()) << r.out;
}

TEST(CliYield, ThePointIsRequiredAndBounded) {
  for (const auto& [args, option] : std::vector<std::pair<std::vector<std::string>, std::string>>{
           {{"yield", "--eps", "0.05", "--L", "10"}, "--phi"},
           {{"yield", "--phi", "0.8", "--L", "10"}, "--eps"},
           {{"yield", "--phi", "2", "--eps", "0.05", "--L", "10"}, "--phi"}}) {
    auto r = run_cli(cat({"--server", "http://127.0.0.1:9"}, args));
    EXPECT_EQ(r.code, 2) << r.all();
    EXPECT_TRUE(has(r.err, option)) << r.all();
  }
}
