// The run filters of wgclient's analysis commands against a real daemon: `fit --strain`, `bands --strain`,
// `export --strain` select among the runs of a point; `critical` and `universality` take the same flags.
#include <gtest/gtest.h>

#include <algorithm>

#include "cli_harness.h"

using namespace wgtest;

TEST(CliRunSelection, AnalysisCommandsTakeTheRunFilters) {
  TempDir dir;
  Daemon d(dir);
  const std::vector<std::string> srv = {"--server", d.url()};
  auto longer = tiny_run_args(0.1, 2);
  *(std::find(longer.begin(), longer.end(), "--strain") + 1) = "1.5";
  for (const auto& args : {tiny_run_args(0.1, 1), longer}) {
    const auto r = run_cli(cat(cat(srv, {"submit", "--wait"}), args));
    ASSERT_EQ(r.code, 0) << r.all();
  }
  const std::vector<std::string> point = {"--phi", "0.7", "--eps", "0.05", "--L", "8"};
  const auto fit = run_cli(cat(cat(srv, {"--json", "fit", "--bootstrap", "0", "--strain", "1.5"}), point));
  EXPECT_EQ(fit.json()["runs_done"], 1) << fit.all();
  const auto bands = run_cli(cat(cat(srv, {"--json", "bands", "--strain", "1"}), point));
  EXPECT_EQ(bands.json()["runs_done"], 1) << bands.all();
  const auto rows = run_cli(cat(srv, {"export", "--strain", "1.5", "--per", "run", "--format", "jsonl"}));
  EXPECT_EQ(rows.code, 0) << rows.all();
  EXPECT_EQ(std::count(rows.out.begin(), rows.out.end(), '\n'), 1) << rows.all();
  for (const char* command : {"critical", "universality"}) {
    const auto r = run_cli(cat(srv, {"--json", command, "--sweep", "none", "--strain", "1"}));
    EXPECT_TRUE(r.json().is_object()) << r.all();
  }
}

// By default fit and bands pool the runs of the most common set of protocol options; --mix-options pools all.
TEST(CliRunSelection, FitTakesOneSetOfProtocolOptionsUnlessMixOptions) {
  TempDir dir;
  Daemon d(dir);
  const std::vector<std::string> srv = {"--server", d.url()};
  // The tiny box of tests/python/test_client.py: at threshold 0.6 every rate keeps runs to fit.
  const std::vector<std::string> grid = {"--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.05,0.1,0.2", "--L", "8",
                                         "--seeds", "3", "--strain", "1.5", "--strain-skip", "0.5", "--snapshots", "6"};
  auto r = run_cli(cat(cat(srv, {"sweep", "--wait"}), grid));
  ASSERT_EQ(r.code, 0) << r.all();
  auto longer = tiny_run_args(0.1, 9);
  *(std::find(longer.begin(), longer.end(), "--strain") + 1) = "2";
  r = run_cli(cat(cat(srv, {"submit", "--wait"}), longer));
  ASSERT_EQ(r.code, 0) << r.all();
  const std::vector<std::string> point = {"--phi", "0.7", "--eps", "0.05", "--L", "8", "--bootstrap", "0",
                                          "--threshold", "0.6"};

  const auto fit = run_cli(cat(cat(srv, {"--json", "fit"}), point));
  ASSERT_EQ(fit.code, 0) << fit.all();
  EXPECT_EQ(fit.json()["runs"]["total"], 9) << fit.out;
  EXPECT_EQ(fit.json()["runs"]["options"]["left_out"], 1) << fit.out;
  EXPECT_EQ(fit.json()["runs"]["options"]["taken"]["strain"], 1.5) << fit.out;
  const auto mixed = run_cli(cat(cat(srv, {"--json", "fit", "--mix-options"}), point));
  ASSERT_EQ(mixed.code, 0) << mixed.all();
  EXPECT_EQ(mixed.json()["runs"]["total"], 10) << mixed.out;
  EXPECT_EQ(mixed.json()["runs"]["options"]["mixed"], true) << mixed.out;
  const auto table = run_cli(cat(cat(srv, {"fit"}), point));
  ASSERT_EQ(table.code, 0) << table.all();
  EXPECT_TRUE(has(table.all(), "1 runs of 1 other sets of protocol options left out")) << table.all();

  const std::vector<std::string> slice = {"--eps", "0.05", "--L", "8"};
  const auto bands = run_cli(cat(cat(srv, {"--json", "bands"}), slice));
  ASSERT_EQ(bands.code, 0) << bands.all();
  EXPECT_EQ(bands.json()["points"][0]["runs"], 9) << bands.out;
  const auto bands_mixed = run_cli(cat(cat(srv, {"--json", "bands", "--mix-options"}), slice));
  EXPECT_EQ(bands_mixed.json()["points"][0]["runs"], 10) << bands_mixed.out;
}
