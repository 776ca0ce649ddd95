// sweep (options, ranges, --file, --wait, deduplication), status of a sweep, fit and bands in their
// three formats, against a real daemon.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "cli_harness.h"

using wgtest::cat;
using wgtest::has;
using wgtest::run_cli;
using wgtest::trim;

namespace {

// 3 shear rates x 2 seeds of the tiny run: enough for a fit (with a lax filter: runs this short are
// all "shear-banded" under the default threshold).
const std::vector<std::string> kSweepGrid = {"--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.1:0.3:0.1", "--L", "8",
                                        "--seeds", "2", "--strain", "1", "--strain-skip", "0.5", "--snapshots", "5"};
const std::vector<std::string> kPoint = {"--phi", "0.7", "--eps", "0.05", "--L", "8"};

class CliSweeps : public ::testing::Test {
 protected:
  wgtest::TempDir dir;
  std::unique_ptr<wgtest::Daemon> daemon;
  void SetUp() override { daemon = std::make_unique<wgtest::Daemon>(dir); }
  wgtest::CliResult cli(const std::vector<std::string>& args) { return run_cli(cat({"--server", daemon->url()}, args)); }
  void run_grid() {
    const auto r = cli(cat({"sweep", "--wait"}, kSweepGrid));
    ASSERT_EQ(r.code, 0) << r.all();
  }
};

}  // namespace

TEST_F(CliSweeps, SweepWithRangesWaitsAndDeduplicates) {
  auto r = cli(cat({"sweep", "--wait"}, kSweepGrid));
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string id = trim(r.out);
  EXPECT_EQ(id, "s1");
  EXPECT_TRUE(has(r.err, "6 runs (6 new, 0 already stored)")) << r.err;
  EXPECT_TRUE(has(r.err, "shear_rate=0.1,0.2,0.3")) << r.err;
  EXPECT_TRUE(has(r.err, "6 of 6 runs done")) << r.err;
  r = cli(cat({"--json", "sweep"}, kSweepGrid));  // the same grid again: every run is reused
  ASSERT_EQ(r.code, 0) << r.all();
  const auto j = r.json();
  EXPECT_EQ(j["created_runs"], 0);
  EXPECT_EQ(j["deduplicated_runs"], 6);
  EXPECT_EQ(j["finished"], true);
  // The range arrived as exact decimals.
  EXPECT_EQ(j["request"]["shear_rate"], nlohmann::json({0.1, 0.2, 0.3}));
}

TEST_F(CliSweeps, SweepFromAFileWithOptionsOverridingIt) {
  const std::string file = dir.file("sweep.json");
  std::ofstream(file) << R"({"phi": [0.7], "eps": 0.05, "shear_rate": [0.1, 0.2], "L": 8, "seeds": [3, 4],
                           "strain": 1, "strain_skip": 0.5, "snapshots": 5})";
  const auto r = cli({"--json", "sweep", "--file", file, "--seeds", "7:8", "--wait"});
  ASSERT_EQ(r.code, 0) << r.all();
  const auto j = r.json();  // the final sweep document
  EXPECT_EQ(j["total"], 4);
  EXPECT_EQ(j["finished"], true);
  for (const auto& run : j["runs"]) {
    EXPECT_GE(run["params"]["seed"], 7);
    EXPECT_LE(run["params"]["seed"], 8);
  }
  std::ofstream(dir.file("bad.json")) << "[1, 2]";
  EXPECT_EQ(cli({"sweep", "--file", dir.file("bad.json")}).code, 2);
}

TEST_F(CliSweeps, SweepRejectedByTheServerExitsOne) {
  const auto r = cli({"sweep", "--phi", "0.7,0.95", "--eps", "0.05", "--shear-rate", "0.1", "--seeds", "1", "--L", "8"});
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "field:   phi")) << r.err;
}

TEST_F(CliSweeps, StatusOfASweepAndListOfSweeps) {
  run_grid();
  auto r = cli({"status", "s1"});
  ASSERT_EQ(r.code, 0) << r.all();
  for (const char* part : {"SWEEP", "s1", "done", "100%", "RUNS"}) EXPECT_TRUE(has(r.out, part)) << r.out;
  r = cli({"--json", "status", "s1"});
  EXPECT_EQ(r.json()[0]["counts"]["done"], 6);
  r = cli({"list", "--sweeps"});
  EXPECT_TRUE(has(r.out, "s1")) << r.out;
  r = cli({"--json", "list", "--sweep", "s1"});
  EXPECT_EQ(r.json().size(), 6u);
}

TEST_F(CliSweeps, CancelASweep) {
  wgtest::TempDir d2;
  wgtest::Daemon idle(d2, {"--workers", "0"});
  const auto srv = std::vector<std::string>{"--server", idle.url()};
  ASSERT_EQ(run_cli(cat(cat(srv, {"sweep"}), kSweepGrid)).code, 0);
  const auto r = run_cli(cat(srv, {"cancel", "s1"}));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.out, "6 runs cancelled")) << r.out;
  const auto s = run_cli(cat(srv, {"--json", "status", "s1"}));
  EXPECT_EQ(s.json()[0]["counts"]["cancelled"], 6);
  // The table counts each state in its own column: 6 cancelled, none failed.
  const auto t = run_cli(cat(srv, {"status", "s1"}));
  ASSERT_EQ(t.code, 0) << t.all();
  std::istringstream lines(t.out);
  std::string header, row;
  std::getline(lines, header);
  std::getline(lines, row);
  std::istringstream h(header), v(row);
  std::map<std::string, std::string> cells;
  for (std::string name, value; h >> name && v >> value;) cells[name] = value;
  EXPECT_EQ(cells["FAILED"], "0") << t.out;
  EXPECT_EQ(cells["CANCELLED"], "6") << t.out;
}

// A failed and a cancelled run at the fitted point: the daemon keeps no result of either, so the Fit
// document does not count them; the report does, from the daemon's run list.
TEST_F(CliSweeps, FitReportsCountFailedAndCancelledRuns) {
  wgtest::TempDir d2;
  auto d = std::make_unique<wgtest::Daemon>(d2, std::vector<std::string>{"--workers", "0"});
  auto srv = std::vector<std::string>{"--server", d->url()};
  ASSERT_EQ(run_cli(cat(cat(srv, {"sweep"}), kSweepGrid)).code, 0);
  const auto extra = run_cli(cat(cat(srv, {"submit"}), wgtest::tiny_run_args(0.1, 9)));
  ASSERT_EQ(extra.code, 0) << extra.all();
  ASSERT_EQ(run_cli(cat(srv, {"cancel", trim(extra.out)})).code, 0);
  d.reset();  // the same store again, now with workers
  std::filesystem::remove(d2.file("port"));
  d = std::make_unique<wgtest::Daemon>(d2);
  srv = {"--server", d->url()};
  const auto failing = run_cli(cat(cat(cat(srv, {"submit"}), wgtest::tiny_run_args(0.1, 10)), {"--dt", "0.08", "--wait"}));
  ASSERT_EQ(failing.code, 1) << failing.all();
  ASSERT_EQ(run_cli(cat(srv, {"status", "s1", "--watch", "--interval", "0.1"})).code, 0);

  auto r = run_cli(cat(cat(srv, {"fit", "--threshold", "100"}), kPoint));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.out, "runs: 6 used of 8 (1 failed, 1 cancelled, 0 without accepted snapshots)")) << r.out;
  r = run_cli(cat(srv, {"fit", "--threshold", "100", "--eps", "0.05", "--L", "8"}));
  ASSERT_EQ(r.code, 0) << r.all();
  std::istringstream lines(r.out);
  std::string title, header, row;
  std::getline(lines, title), std::getline(lines, header), std::getline(lines, row);
  EXPECT_TRUE(has(header, "DONE  FAILED  CANCELLED")) << r.out;
  EXPECT_TRUE(has(row, "  6       1          1")) << r.out;
}

TEST_F(CliSweeps, EmptyAnswersExitFourAndSayWhatIsThere) {
  run_grid();
  // No runs at this L at all.
  auto r = cli({"fit", "--eps", "0.05", "--L", "20"});
  EXPECT_EQ(r.code, 4) << r.all();
  EXPECT_TRUE(has(r.err, "no runs at eps = 0.05, L = 20")) << r.err;
  // No runs at this phi: the message names the phi that has them, not "no done runs at this eps and L".
  for (const char* command : {"fit", "bands"}) {
    r = cli({command, "--phi", "0.6", "--eps", "0.05", "--L", "8"});
    EXPECT_EQ(r.code, 4) << command << "\n" << r.all();
    EXPECT_TRUE(has(r.err, "no runs at phi = 0.6, eps = 0.05, L = 8; the runs at this eps and L are at phi = 0.7 "
                           "(6 done)"))
        << r.err;
  }
  // Done runs the filter cannot judge (no stripe profiles): counted, and said why.
  auto grid = kSweepGrid;
  grid[1] = "0.65";
  ASSERT_EQ(cli(cat(cat({"sweep", "--wait"}, grid), {"--param", "profiles=false"})).code, 0);
  r = cli({"bands", "--phi", "0.65", "--eps", "0.05", "--L", "8"});
  EXPECT_EQ(r.code, 4) << r.all();
  EXPECT_TRUE(has(r.err, "runs at phi = 0.65, eps = 0.05, L = 8: 6 done; no done run has the stripe profiles")) << r.err;
  r = cli({"list", "--state", "failed"});
  EXPECT_EQ(r.code, 4) << r.all();
  EXPECT_TRUE(has(r.err, "no runs match")) << r.err;
}

// One run at each of three rates: skipping the sparse rates would leave none, so nothing suggests it. Then
// two runs at each of those and one at a fourth: leaving the fourth out makes a fit, and the hint names
// the client's own flag.
TEST_F(CliSweeps, SparseRatesHintOnlyWhereSkippingHelpsAndNamesTheClientsFlag) {
  const std::vector<std::string> one_seed = {"--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.1:0.3:0.1", "--L", "8",
                                             "--seeds", "1", "--strain", "1", "--strain-skip", "0.5", "--snapshots", "5"};
  const auto r1 = cli(cat({"sweep", "--wait"}, one_seed));
  ASSERT_EQ(r1.code, 0) << r1.all();
  for (const char* format : {"table", "json"}) {
    const auto r = cli(cat({"fit", "--threshold", "100", "--format", format}, kPoint));
    EXPECT_EQ(r.code, 1) << r.all();
    EXPECT_TRUE(has(r.out + r.err, "too few shear rates")) << r.all();
    EXPECT_FALSE(has(r.out + r.err, "skip-sparse")) << r.all();
    EXPECT_FALSE(has(r.out + r.err, "skip_sparse")) << r.all();
  }
  run_grid();
  const auto extra = cli(cat({"submit", "--wait"}, wgtest::tiny_run_args(0.4, 1)));
  ASSERT_EQ(extra.code, 0) << extra.all();
  for (const char* format : {"table", "json"}) {
    const auto r = cli(cat({"fit", "--threshold", "100", "--format", format}, kPoint));
    EXPECT_EQ(r.code, 1) << r.all();
    const std::string shown = std::string(format) == "table" ? r.out : r.err;
    EXPECT_TRUE(has(shown, "--skip-sparse")) << shown;
    EXPECT_FALSE(has(r.out + r.err, "skip_sparse_rates")) << r.all();
  }
  EXPECT_EQ(cli(cat({"fit", "--threshold", "100", "--skip-sparse"}, kPoint)).code, 0);
}

TEST_F(CliSweeps, FitTable) {
  run_grid();
  const auto r = cli(cat({"fit", "--threshold", "100"}, kPoint));
  ASSERT_EQ(r.code, 0) << r.all();
  for (const char* part : {"sigma_a = a_xy =", "±", "sigma_xy", "sigma_xx", "sigma_yy", "CHI2/DOF", "nu theory",
                           "n_a nu eps", "sigma_a / (n_a nu eps)", "sigma_a / (phi nu eps)", "shear-band probability",
                           "Error against CPU time", "to 5%"})
    EXPECT_TRUE(has(r.out, part)) << part << "\n" << r.out;
}

TEST_F(CliSweeps, FitJsonAndCsv) {
  run_grid();
  auto r = cli(cat({"--json", "fit", "--threshold", "100"}, kPoint));
  ASSERT_EQ(r.code, 0) << r.all();
  const auto j = r.json();
  ASSERT_TRUE(j["sigma_a"].is_number()) << j.dump();
  EXPECT_TRUE(j["sigma_a_err"].is_number());
  EXPECT_TRUE(j["theory"]["ratio_na"].is_number());
  EXPECT_TRUE(j["error_vs_cpu"]["points"].is_array());
  r = cli(cat({"fit", "--threshold", "100", "--format", "csv"}, kPoint));
  ASSERT_EQ(r.code, 0) << r.all();
  const auto rows = wgtest::parse_csv(r.out);
  ASSERT_EQ(rows.size(), 1u + 4 * 3);  // header + 4 components x 3 shear rates
  EXPECT_EQ(rows[0][0], "phi");
  EXPECT_EQ(rows[0][3], "component");
  for (std::size_t i = 1; i < rows.size(); ++i) {
    ASSERT_EQ(rows[i].size(), rows[0].size());
    if (rows[i][3] == "xy") {
      EXPECT_EQ(std::stod(rows[i][15]), j["sigma_a"].get<double>());
    }
  }
}

TEST_F(CliSweeps, FitThatCannotBeMadeExitsOneAndSaysWhy) {
  run_grid();
  auto r = cli(cat({"fit", "--filter", "local"}, kPoint));  // every snapshot of these short runs is rejected
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.out, "no fit")) << r.out;
  r = cli({"fit", "--eps", "0.05", "--L", "8", "--threshold", "100"});  // every phi: a summary line each
  EXPECT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.out, "PHI")) << r.out;
}

TEST_F(CliSweeps, BandsInThreeFormats) {
  run_grid();
  auto r = cli({"bands", "--eps", "0.05", "--L", "8", "--filter", "local"});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.out, "PROBABILITY")) << r.out;
  EXPECT_TRUE(has(r.out, "0.7")) << r.out;
  r = cli({"--json", "bands", "--eps", "0.05", "--L", "8", "--filter", "local"});
  ASSERT_EQ(r.code, 0) << r.all();
  const auto j = r.json();
  ASSERT_EQ(j["points"].size(), 1u);
  EXPECT_EQ(j["points"][0]["probability"], 1.0);
  r = cli({"bands", "--eps", "0.05", "--L", "8", "--filter", "local", "--format", "csv"});
  const auto rows = wgtest::parse_csv(r.out);
  ASSERT_EQ(rows.size(), 1u + 1 + 3);  // header, the phi, its 3 shear rates
  EXPECT_EQ(rows[0][4], "probability");
  EXPECT_EQ(std::stod(rows[1][4]), 1.0);
  EXPECT_EQ(cli({"--json", "bands", "--eps", "0.05", "--L", "8", "--format", "csv"}).code, 2);
}

// Seven runs at one shear rate and two at the others: the table names the uneven design under the point.
TEST_F(CliSweeps, BandsWarnOfUnevenlySampledShearRates) {
  run_grid();
  const auto r = cli({"sweep", "--wait", "--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.1", "--L", "8", "--seeds",
                      "7", "--strain", "1", "--strain-skip", "0.5", "--snapshots", "5"});
  ASSERT_EQ(r.code, 0) << r.all();
  const auto b = cli({"bands", "--eps", "0.05", "--L", "8", "--filter", "local"});
  ASSERT_EQ(b.code, 0) << b.all();
  EXPECT_TRUE(has(b.out, "warning (phi 0.7): the shear rates are unevenly sampled (7 runs at shear rate 0.1, 2 runs at "
                         "shear rate 0.2)")) << b.out;
}

// A cosine sweep end to end: the grid options of the cosine protocol as lists, the runs listed and shown
// with their protocol, kept apart from the shear runs by list --protocol.
TEST_F(CliSweeps, CosineSweepWithListsRunsAndIsListedByProtocol) {
  const std::vector<std::string> cosine = {"--protocol", "cosine", "--phi", "0.7", "--eps", "0.05", "--L", "6",
                                           "--force-amplitude", "0.01,0.02", "--time", "2", "--time-skip", "1",
                                           "--snapshots", "2"};
  auto r = cli(cat({"sweep", "--wait"}, cosine));
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string id = trim(r.out);
  EXPECT_TRUE(has(r.err, "2 runs (2 new, 0 already stored)")) << r.err;
  EXPECT_TRUE(has(r.err, "protocol=cosine")) << r.err;
  EXPECT_TRUE(has(r.err, "force_amplitude=0.01,0.02")) << r.err;
  EXPECT_TRUE(has(r.err, "2 of 2 runs done")) << r.err;
  const auto s = cli({"--json", "status", id});
  ASSERT_EQ(s.code, 0) << s.all();
  EXPECT_EQ(s.json()[0]["request"]["force_amplitude"], nlohmann::json({0.01, 0.02}));
  const auto status = s.json();
  for (const auto& run : status[0]["runs"]) {
    EXPECT_EQ(run["protocol"], "cosine");
    EXPECT_EQ(run["params"]["time"], 2.0);
  }
  run_grid();  // shear runs next to them

  // list --protocol: the table shows the protocol and the cosine runs' force; the shear runs' rate.
  auto l = cli({"list", "--protocol", "cosine"});
  ASSERT_EQ(l.code, 0) << l.all();
  EXPECT_TRUE(has(l.out, "PROTOCOL")) << l.out;
  EXPECT_TRUE(has(l.out, "FORCE")) << l.out;
  std::istringstream lines(l.out);
  std::string line;
  std::getline(lines, line);  // the header
  int rows = 0;
  for (; std::getline(lines, line); ++rows) EXPECT_TRUE(has(line, " cosine ")) << line;
  EXPECT_EQ(rows, 2) << l.out;
  EXPECT_TRUE(has(l.out, "0.02")) << l.out;
  auto shear = cli({"--json", "list", "--protocol", "shear"});
  ASSERT_EQ(shear.code, 0) << shear.all();
  EXPECT_EQ(shear.json().size(), 6u);
  for (const auto& run : shear.json()) EXPECT_EQ(run["protocol"], "shear");
  EXPECT_EQ(cli({"--json", "list"}).json().size(), 8u);
  EXPECT_EQ(cli({"list", "--protocol", "couette"}).code, 2);

  // The same sweep again reuses both runs; a fit at the cosine point has no shear runs to fit.
  r = cli(cat({"--json", "sweep"}, cosine));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(r.json()["deduplicated_runs"], 2);
  const auto fit = cli({"fit", "--phi", "0.7", "--eps", "0.05", "--L", "6"});
  EXPECT_EQ(fit.code, 4) << fit.all();
  EXPECT_TRUE(has(fit.err, "no runs at phi = 0.7, eps = 0.05, L = 6")) << fit.err;  // counted: shear runs
}

TEST_F(CliSweeps, CosineSweepAndSubmitErrorsNameTheOptions) {
  const std::vector<std::string> point = {"--phi", "0.7", "--eps", "0.05", "--L", "6", "--time", "2",
                                          "--time-skip", "1", "--snapshots", "2"};
  auto r = cli(cat({"sweep", "--protocol", "cosine", "--shear-rate", "0.1,0.2"}, point));
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_TRUE(has(r.err, "--shear-rate: not a parameter of protocol cosine")) << r.err;
  EXPECT_TRUE(has(r.err, "--force-amplitude")) << r.err;
  r = cli(cat({"sweep", "--protocol", "cosine"}, point));
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_TRUE(has(r.err, "sweep --protocol cosine needs --force-amplitude")) << r.err;
  r = cli({"sweep", "--phi", "0.7", "--eps", "0.05", "--force-amplitude", "0.01"});
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_TRUE(has(r.err, "--force-amplitude: not a parameter of protocol shear")) << r.err;
  // What the daemon refuses names the option to change.
  r = cli(cat({"sweep", "--protocol", "cosine", "--force-amplitude", "0.01,200"}, point));
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "field:   force_amplitude[1] (option --force-amplitude)")) << r.err;
  EXPECT_TRUE(has(r.err, "grid run 1")) << r.err;
  r = cli(cat({"submit", "--protocol", "cosine"}, point));
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "field:   force_amplitude (option --force-amplitude)")) << r.err;
  r = cli(cat({"submit", "--protocol", "cosine", "--force-amplitude", "0.01", "--strain", "3"}, point));
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "field:   strain (option --strain)")) << r.err;
  // A cosine run submitted alone, with a ramp from force_start.
  r = cli(cat({"--json", "submit", "--protocol", "cosine", "--force-amplitude", "0.01", "--force-start", "0.05",
               "--ramp-time", "1"},
              point));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(r.json()["protocol"], "cosine");
  EXPECT_EQ(r.json()["params"]["force_start"], 0.05);
  const auto help = cli({"sweep", "--help"});
  for (const char* option : {"--force-amplitude", "--force-start", "--ramp-time", "--shear-rate", "--protocol"})
    EXPECT_TRUE(has(help.out, option)) << option << "\n" << help.out;
}
