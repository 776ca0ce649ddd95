// wgclient critical and universality against a real daemon holding small cosine ramp runs and runs held
// after a flowing start: the table and the JSON are the daemon's documents (the sustained reading as F_c,
// the ramp's beside it, every warning printed), an empty store exits 4 with a hint, and bad options exit 2.
#include <gtest/gtest.h>

#include "cli_harness.h"

using wgtest::cat;
using wgtest::has;
using wgtest::run_cli;

namespace {

// Two seeds of a decreasing ramp that arrests well before its end (L = 10, 300 tau: ~0.5 s each).
const std::vector<std::string> kRamps = {"--protocol", "cosine", "--phi", "0.8", "--eps", "0.05", "--L", "10",
                                         "--force-start", "0.2", "--force-amplitude", "0", "--ramp-time", "300",
                                         "--time", "300", "--time-skip", "0", "--snapshots", "5",
                                         "--arrest-window", "10", "--seeds", "2"};
// Two seeds held at 0.01 (they arrest) and at 0.2 (they flow to the end) after a flowing start at 0.25.
const std::vector<std::string> kHeld = {"--protocol", "cosine", "--phi", "0.8", "--eps", "0.05", "--L", "10",
                                        "--force-start", "0.25", "--force-amplitude", "0.01,0.2", "--ramp-time", "20",
                                        "--time", "300", "--time-skip", "0", "--snapshots", "5",
                                        "--arrest-window", "10", "--seeds", "2"};

}  // namespace

TEST(CliCritical, CriticalAndUniversalityShowTheDaemonsDocuments) {
  wgtest::TempDir dir;
  wgtest::Daemon daemon(dir);
  auto cli = [&](const std::vector<std::string>& args) { return run_cli(cat({"--server", daemon.url()}, args), {}, 120); };

  auto r = cli({"critical"});
  EXPECT_EQ(r.code, 4) << r.all();
  EXPECT_TRUE(has(r.err, "sweep --protocol cosine")) << r.all();
  r = cli({"universality"});
  EXPECT_EQ(r.code, 4) << r.all();

  r = cli(cat({"sweep", "--wait"}, kRamps));
  ASSERT_EQ(r.code, 0) << r.all();
  // Ramps only: the ramp reading, said so on screen; no sustained point, so no B.
  r = cli({"critical", "--L", "10"});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.out, "F_c is the ramp reading")) << r.out;
  r = cli({"universality", "--L", "10"});
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.out, "only the ramp reading")) << r.all();

  r = cli(cat({"sweep", "--wait"}, kHeld));
  ASSERT_EQ(r.code, 0) << r.all();
  r = cli({"--json", "critical", "--phi", "0.8", "--eps", "0.05", "--L", "10"});
  ASSERT_EQ(r.code, 0) << r.all();
  const auto doc = r.json();
  ASSERT_EQ(doc["points"].size(), 1u) << r.out;
  const auto& point = doc["points"][0];
  EXPECT_EQ(point["reading"], "sustained") << r.out;
  EXPECT_EQ(point["runs_used"], 4);
  EXPECT_DOUBLE_EQ(point["F_c"].get<double>(), 0.105) << r.out;
  ASSERT_TRUE(point["F_c_ramp"].is_number()) << r.out;

  r = cli({"critical", "--L", "10"});
  ASSERT_EQ(r.code, 0) << r.all();
  for (const char* column : {"F_c (F_cap)", "reading", "F_c_ramp (F_cap)", "ramp rate (F_cap/tau)", "nu_cosine",
                             "nu_theory", "nu_shear"})
    EXPECT_TRUE(has(r.out, column)) << column << " in\n" << r.out;
  EXPECT_FALSE(has(r.out, "F_c (F_c)")) << r.out;
  EXPECT_TRUE(has(r.out, "sustained")) << r.out;
  EXPECT_TRUE(has(r.out, "0.105 ± 0.095")) << r.out;
  // Every warning of the document is printed (disagreeing ramp rates among them when there are any).
  for (const auto& w : point["warnings"]) EXPECT_TRUE(has(r.out, w.get<std::string>())) << w << " in\n" << r.out;

  r = cli({"universality", "--L", "10"});
  EXPECT_TRUE(has(r.out, "B = ")) << r.all();
  EXPECT_TRUE(has(r.out, "(error statistical; statistical ")) << r.all();
  EXPECT_TRUE(has(r.out, "1 sustained points")) << r.all();
  EXPECT_TRUE(has(r.out, "the paper: 0.2")) << r.all();
  // One point has no spread between points: B is fitted from the point's error alone.
  EXPECT_EQ(r.code, 0) << r.all();

  r = cli({"--json", "universality", "--L", "12"});
  EXPECT_EQ(r.code, 4) << r.all();
  r = cli({"critical", "--phi", "2"});
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_TRUE(has(r.err, "--phi")) << r.all();
}
