// wgclient submit|sweep --preset against a real daemon (queue only): the preset's values at the run's L, the
// same run as the values given by hand, and the refusal of a value the preset sets, named by its option.
#include <gtest/gtest.h>

#include "cli_harness.h"

using wgtest::cat;
using wgtest::has;
using wgtest::run_cli;

TEST(CliPresets, SubmitAndSweepTakeAPreset) {
  wgtest::TempDir dir;
  wgtest::Daemon daemon(dir, {"--workers", "0"});
  const auto cli = [&](const std::vector<std::string>& args) { return run_cli(cat({"--server", daemon.url()}, args)); };
  const std::vector<std::string> point = {"--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.1"};

  auto r = cli(cat({"--json", "submit"}, cat(point, {"--L", "10", "--preset", "strain-10L"})));
  ASSERT_EQ(r.code, 0) << r.all();
  const auto run = r.json();
  EXPECT_EQ(run["params"]["strain"], 100.0);
  EXPECT_EQ(run["params"]["strain_skip"], 40.0);
  EXPECT_EQ(run["params"]["snapshots"], 150);
  r = cli(cat({"--json", "submit"}, cat(point, {"--L", "10", "--strain", "100", "--strain-skip", "40"})));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(r.json()["deduplicated"], true);
  EXPECT_EQ(r.json()["id"], run["id"]);

  r = cli(cat({"submit"}, cat(point, {"--preset", "paper", "--strain", "5"})));
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "preset 'paper' sets strain")) << r.err;
  EXPECT_TRUE(has(r.err, "field:   strain (option --strain)")) << r.err;
  r = cli(cat({"submit"}, cat(point, {"--preset", "strain10"})));
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "field:   preset (option --preset)")) << r.err;
  EXPECT_TRUE(has(r.err, "allowed: \"strain-10\", \"strain-10L\", \"paper\"")) << r.err;

  r = cli(cat({"--json", "sweep"}, cat(point, {"--L", "10,20", "--preset", "strain-10L"})));
  ASSERT_EQ(r.code, 0) << r.all();
  const auto sweep = r.json();
  EXPECT_EQ(sweep["request"]["preset"], "strain-10L");
  ASSERT_EQ(sweep["runs"].size(), 2u);
  EXPECT_EQ(sweep["deduplicated_runs"], 1) << "the L = 10 run submitted above";
  for (const auto& p : sweep["runs"])
    EXPECT_EQ(p["params"]["strain"].get<double>(), 10 * p["params"]["L"].get<double>()) << p;
}
