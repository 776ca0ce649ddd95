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
