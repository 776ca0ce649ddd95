// submit, status, list, fetch, cancel, retry against a real daemon; both output formats; exit 1 on a
// 422 with the problem detail.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli_harness.h"

using wgtest::cat;
using wgtest::has;
using wgtest::run_cli;
using wgtest::trim;

namespace {

class CliRuns : public ::testing::Test {
 protected:
  wgtest::TempDir dir;
  std::unique_ptr<wgtest::Daemon> daemon;
  void SetUp() override { daemon = std::make_unique<wgtest::Daemon>(dir); }
  wgtest::CliResult cli(const std::vector<std::string>& args) { return run_cli(cat({"--server", daemon->url()}, args)); }
  // Submits the tiny run, waits for it, returns its id.
  std::string done_run(double rate = 0.1, int seed = 1) {
    const auto r = cli(cat({"submit", "--wait"}, wgtest::tiny_run_args(rate, seed)));
    EXPECT_EQ(r.code, 0) << r.all();
    return trim(r.out);
  }
};

}  // namespace

TEST_F(CliRuns, SubmitPrintsTheIdAndJsonGivesTheRecord) {
  auto r = cli(cat({"submit"}, wgtest::tiny_run_args()));
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string id = trim(r.out);
  EXPECT_EQ(id.size(), 16u) << r.out;
  r = cli(cat({"--json", "submit"}, wgtest::tiny_run_args()));  // identical: deduplicated
  ASSERT_EQ(r.code, 0) << r.all();
  const auto j = r.json();
  EXPECT_EQ(j["id"], id);
  EXPECT_EQ(j["deduplicated"], true);
  EXPECT_EQ(j["params"]["L"], 8.0);
  EXPECT_EQ(j["params"]["snapshots"], 5);
}

TEST_F(CliRuns, SubmitWaitRunsToCompletion) {
  const auto r = cli(cat({"submit", "--wait"}, wgtest::tiny_run_args()));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(trim(r.out).size(), 16u) << "no progress bar when stdout is not a terminal: " << r.out;
  EXPECT_TRUE(has(r.err, ": done")) << r.err;
  const auto s = cli({"--json", "status", trim(r.out)});
  ASSERT_EQ(s.code, 0) << s.all();
  EXPECT_EQ(s.json()[0]["state"], "done");
  EXPECT_EQ(s.json()[0]["progress"], 1.0);
}

TEST_F(CliRuns, SubmitWaitJsonPrintsTheFinalRecord) {
  const auto r = cli(cat({"submit", "--wait", "--json", "--dt", "auto", "--integrator", "verlet"}, wgtest::tiny_run_args()));
  ASSERT_EQ(r.code, 0) << r.all();
  const auto j = r.json();
  EXPECT_EQ(j["state"], "done");
  EXPECT_EQ(j["params"]["integrator"], "verlet");
  EXPECT_TRUE(j["cpu_seconds"].is_number());
}

TEST_F(CliRuns, ServerRejectionExitsOneWithTheProblemDetail) {
  // Each value in its own range, the pair not: the daemon refuses it.
  auto r = cli({"submit", "--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.1", "--strain", "1", "--strain-skip", "2"});
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "422")) << r.err;
  EXPECT_TRUE(has(r.err, "Unprocessable")) << r.err;
  EXPECT_TRUE(has(r.err, "field:   strain_skip")) << r.err;
  EXPECT_TRUE(has(r.err, "allowed: [0, strain)")) << r.err;
  // A value outside its own range is refused before anything is sent, with the table's range.
  r = cli({"submit", "--phi", "2", "--eps", "0.05", "--shear-rate", "0.1"});
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_TRUE(has(r.err, "--phi: value 2 is out of range (allowed: [0.05, 0.9])")) << r.err;
  // The seed is compared as an integer: 2^53 + 1 is refused (as a double it would be 2^53, the largest seed).
  r = cli({"submit", "--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.1", "--seed", "9007199254740993"});
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_TRUE(has(r.err, "--seed: value 9007199254740993 is out of range (allowed: integer [0, 2^53])")) << r.err;
  r = cli({"--json", "submit", "--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.1", "--param", "bogus=1"});
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_EQ(r.json()["problem"]["status"], 422);
  EXPECT_EQ(r.json()["problem"]["field"], "bogus");
}

TEST_F(CliRuns, UnknownIdsExitOne) {
  auto r = cli({"status", "0123456789abcdef"});
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "404")) << r.err;
  EXPECT_EQ(cli({"status", "s999"}).code, 1);
  EXPECT_EQ(cli({"fetch", "0123456789abcdef"}).code, 1);
  EXPECT_EQ(cli({"cancel", "0123456789abcdef"}).code, 1);
  EXPECT_EQ(cli({"retry", "0123456789abcdef"}).code, 1);
}

TEST_F(CliRuns, StatusTableAndJson) {
  const std::string id = done_run();
  auto r = cli({"status", id});
  ASSERT_EQ(r.code, 0) << r.all();
  for (const char* col : {"ID", "STATE", "PROGRESS", "ETA", "CPU"}) EXPECT_TRUE(has(r.out, col)) << r.out;
  EXPECT_TRUE(has(r.out, id));
  EXPECT_TRUE(has(r.out, "done"));
  EXPECT_TRUE(has(r.out, "100%"));
  r = cli({"status"});  // nothing active
  EXPECT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.out, "nothing queued or running")) << r.out;
  r = cli({"status", "--json"});
  EXPECT_EQ(r.json(), nlohmann::json::array());
}

TEST_F(CliRuns, StatusWatchWaitsUntilDone) {
  const auto s = cli(cat({"submit"}, wgtest::tiny_run_args(0.1, 7)));
  ASSERT_EQ(s.code, 0) << s.all();
  const auto r = cli({"status", trim(s.out), "--watch", "--interval", "0.1"});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.out, "done")) << r.out;
  EXPECT_FALSE(has(r.out, "\x1b[")) << "no terminal: no redrawing";
}

TEST_F(CliRuns, ListFiltersAndLimits) {
  done_run(0.1, 1);
  done_run(0.2, 2);
  auto r = cli({"--json", "list"});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(r.json().size(), 2u);
  r = cli({"--json", "list", "--shear-rate", "0.2"});
  ASSERT_EQ(r.json().size(), 1u);
  EXPECT_EQ(r.json()[0]["params"]["seed"], 2);
  r = cli({"--json", "list", "--limit", "1"});
  EXPECT_EQ(r.json().size(), 1u);
  r = cli({"--json", "list", "--state", "queued"});
  EXPECT_EQ(r.json().size(), 0u);
  r = cli({"list", "--state", "done"});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(std::count(r.out.begin(), r.out.end(), '\n'), 3) << r.out;  // header + 2 runs
}

TEST_F(CliRuns, FetchJsonAndCsvReadBack) {
  const std::string id = done_run();
  auto r = cli({"fetch", id});
  ASSERT_EQ(r.code, 0) << r.all();
  const auto result = r.json();
  EXPECT_EQ(result["status"], "ok");
  ASSERT_EQ(result["snapshots"].size(), 5u);

  r = cli({"fetch", id, "--format", "csv"});
  ASSERT_EQ(r.code, 0) << r.all();
  const auto rows = wgtest::parse_csv(r.out);
  ASSERT_EQ(rows.size(), 6u);  // header + 5 snapshots
  const auto& h = rows[0];
  // The run's rows of the tidy export, with the profiles (docs/api.md, Export).
  for (const char* c : {"run_id", "snapshot_strain", "stress_xy", "stress_xx", "stress_yy", "bridges", "ruptures",
                        "energy_total", "v_y_0", "v_y_9", "window_v_y_0", "judged", "accepted"})
    EXPECT_NE(std::find(h.begin(), h.end(), c), h.end()) << c;
  const auto col = [&](const char* c) { return std::find(h.begin(), h.end(), c) - h.begin(); };
  for (std::size_t i = 0; i < 5; ++i) {
    ASSERT_EQ(rows[i + 1].size(), h.size());
    EXPECT_EQ(rows[i + 1][col("run_id")], id);
    EXPECT_EQ(std::stod(rows[i + 1][col("snapshot_strain")]), result["snapshots"][i]["strain"].get<double>());
    EXPECT_TRUE(rows[i + 1][col("accepted")] == "true" || rows[i + 1][col("accepted")] == "false");
    EXPECT_EQ(std::stod(rows[i + 1][col("stress_xy")]), result["snapshots"][i]["stress"]["xy"].get<double>());
    EXPECT_EQ(std::stod(rows[i + 1][col("v_y_3")]), result["snapshots"][i]["stripes"]["v_y"][3].get<double>());
  }
}

TEST_F(CliRuns, FetchToFileAndPythonCsvReadsIt) {
  const std::string id = done_run();
  const std::string file = dir.file("run.csv");
  const auto r = cli({"fetch", id, "--format", "csv", "-o", file});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(r.out.empty());
  EXPECT_TRUE(has(r.err, "5 snapshots")) << r.err;
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(wgtest::parse_csv(ss.str()).size(), 6u);
  // An independent reader, when one is installed.
  if (std::system("python3 -c 'import csv' >/dev/null 2>&1") != 0) GTEST_SKIP() << "no python3 for the csv-module check";
  const std::string cmd = "python3 -c \"import csv,sys; rows=list(csv.reader(open(sys.argv[1]))); "
                          "assert len(rows)==6 and len({len(r) for r in rows})==1; "
                          "float(rows[1][rows[0].index('stress_xy')])\" " + file;
  EXPECT_EQ(std::system(cmd.c_str()), 0);
}

TEST_F(CliRuns, FetchOfAnUnfinishedRunIsAConflict) {
  wgtest::TempDir d2;
  wgtest::Daemon idle(d2, {"--workers", "0"});  // queues, computes nothing
  const auto s = run_cli(cat({"--server", idle.url(), "submit"}, wgtest::tiny_run_args()));
  ASSERT_EQ(s.code, 0) << s.all();
  const auto r = run_cli({"--server", idle.url(), "fetch", trim(s.out)});
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "409")) << r.err;
}

TEST_F(CliRuns, CancelAndRetry) {
  wgtest::TempDir d2;
  wgtest::Daemon idle(d2, {"--workers", "0"});
  const auto srv = std::vector<std::string>{"--server", idle.url()};
  const auto s = run_cli(cat(cat(srv, {"submit"}), wgtest::tiny_run_args()));
  ASSERT_EQ(s.code, 0) << s.all();
  const std::string id = trim(s.out);
  auto r = run_cli(cat(srv, {"cancel", id}));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.out, "cancelled")) << r.out;
  r = run_cli(cat(srv, {"cancel", id}));  // already cancelled: 409
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "409"));
  r = run_cli(cat(srv, {"--json", "retry", id}));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(r.json()["state"], "queued");
  r = run_cli(cat(srv, {"--json", "status", id}));
  EXPECT_EQ(r.json()[0]["state"], "queued");
}

TEST_F(CliRuns, CancelAndRetryASweep) {
  wgtest::TempDir d2;
  wgtest::Daemon idle(d2, {"--workers", "0"});  // the sweep's runs stay queued
  const auto srv = std::vector<std::string>{"--server", idle.url()};
  const auto s = run_cli(cat(srv, {"sweep", "--phi", "0.7", "--eps", "0.05", "--shear-rate", "0.1,0.2", "--L", "8",
                                   "--seeds", "2", "--strain", "1", "--strain-skip", "0.5", "--snapshots", "5"}));
  ASSERT_EQ(s.code, 0) << s.all();
  const std::string sweep = trim(s.out);
  auto r = run_cli(cat(srv, {"cancel", sweep}));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.out, sweep + " 4 runs cancelled")) << r.out;
  r = run_cli(cat(srv, {"--json", "status", sweep}));
  EXPECT_EQ(r.json()[0]["counts"]["cancelled"], 4) << r.out;
  r = run_cli(cat(srv, {"retry", sweep}));
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.out, sweep + " 4 runs queued again")) << r.out;
  r = run_cli(cat(srv, {"--json", "status", sweep}));
  EXPECT_EQ(r.json()[0]["counts"]["queued"], 4) << r.out;
  r = run_cli(cat(srv, {"retry", "s99"}));  // no such sweep
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "404")) << r.err;
}

TEST_F(CliRuns, WaitSaysSoWhenTheDaemonHasNoWorkers) {
  wgtest::TempDir d2;
  wgtest::Daemon idle(d2, {"--workers", "0"});
  const auto srv = std::vector<std::string>{"--server", idle.url()};
  const auto r = run_cli(cat(cat(srv, {"submit", "--wait"}), wgtest::tiny_run_args()), {}, 3);  // killed after 3 s
  EXPECT_TRUE(has(r.err, "warning: the daemon has no workers (started with --workers 0)")) << r.all();
  EXPECT_TRUE(has(r.err, "test harness: wgclient killed")) << r.all();  // it waits on
  // With workers, no warning.
  const auto w = cli(cat({"submit", "--wait"}, wgtest::tiny_run_args(0.1, 7)));
  EXPECT_EQ(w.code, 0) << w.all();
  EXPECT_FALSE(has(w.err, "warning")) << w.all();
}

TEST_F(CliRuns, WaitEndsWithExitOneWhenTheRunIsCancelled) {
  wgtest::TempDir d2;
  wgtest::Daemon idle(d2, {"--workers", "0"});  // the run stays queued until the cancel
  const auto srv = std::vector<std::string>{"--server", idle.url()};
  const auto s = run_cli(cat(cat(srv, {"submit"}), wgtest::tiny_run_args()));
  ASSERT_EQ(s.code, 0) << s.all();
  const std::string id = trim(s.out);
  std::thread canceller([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    run_cli(cat(srv, {"cancel", id}));
  });
  const auto r = run_cli(cat(srv, {"status", id, "--watch", "--interval", "0.1"}), {}, 30);
  canceller.join();
  EXPECT_EQ(r.code, 0) << r.all();  // status --watch reports, it does not judge
  EXPECT_TRUE(has(r.out, "cancelled")) << r.out;
  std::thread canceller2([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(800));
    run_cli(cat(srv, {"cancel", id}));
  });
  const auto w = run_cli(cat(srv, {"retry", id, "--wait"}), {}, 30);  // requeued, then cancelled meanwhile
  canceller2.join();
  EXPECT_EQ(w.code, 1) << w.all();
  EXPECT_TRUE(has(w.err, "cancelled")) << w.err;
}

TEST_F(CliRuns, ProgressBarOnlyWhenStdoutIsATerminal) {
  const auto args = cat({"--server", daemon->url(), "submit", "--wait"}, wgtest::tiny_run_args(0.1, 11));
  const auto tty = run_cli(args, {}, 60, true);
  ASSERT_EQ(tty.code, 0) << tty.all();
  EXPECT_TRUE(has(tty.out, "[")) << tty.out;     // the bar
  EXPECT_TRUE(has(tty.out, "\x1b[")) << tty.out;  // redrawn in place
  EXPECT_TRUE(has(tty.out, "%")) << tty.out;
  const auto quiet = run_cli(cat({"--quiet"}, args), {}, 60, true);
  ASSERT_EQ(quiet.code, 0) << quiet.all();
  EXPECT_FALSE(has(quiet.out, "\x1b[")) << "--quiet draws no bar";
  EXPECT_TRUE(quiet.err.empty()) << quiet.err;
  const auto pipe = run_cli(args);
  EXPECT_FALSE(has(pipe.out, "\x1b[")) << pipe.out;
}

TEST_F(CliRuns, ExtendPrintsTheChildAndWaits) {
  const std::string parent = done_run(0.1, 21);  // strain 1 from 0.5, 5 snapshots: spacing 0.125
  auto r = cli({"extend", parent, "--strain", "1.25", "--wait"});
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string child = trim(r.out);
  ASSERT_EQ(child.size(), 16u) << r.out;
  EXPECT_NE(child, parent);
  EXPECT_TRUE(has(r.err, ": done")) << r.err;
  r = cli({"--json", "status", child});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(r.json()[0]["parent"], parent);
  EXPECT_EQ(r.json()[0]["params"]["strain"], 1.25);
  EXPECT_EQ(r.json()[0]["params"]["snapshots"], 7);
  r = cli({"--json", "extend", parent, "--strain", "1.25"});  // the same child
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(r.json()["id"], child);
  EXPECT_EQ(r.json()["reused"], true);
  r = cli({"extend", parent, "--strain", "1"});  // not longer: 400
  EXPECT_EQ(r.code, 1) << r.all();
  EXPECT_TRUE(has(r.err, "400") && has(r.err, "strain") && has(r.err, "not longer")) << r.err;
  r = cli({"extend", parent});  // no length
  EXPECT_EQ(r.code, 2) << r.all();
}

TEST_F(CliRuns, ExtendMeetsTheStrainAPersonTypes) {
  // 150 snapshots over strain 1.5 from 0 (spacing 1.5 / 149), extended to 2.5: met, with 249 snapshots.
  auto args = wgtest::tiny_run_args(0.1, 23);
  *(std::find(args.begin(), args.end(), "--strain") + 1) = "1.5";
  *(std::find(args.begin(), args.end(), "--strain-skip") + 1) = "0";
  *(std::find(args.begin(), args.end(), "--snapshots") + 1) = "150";
  auto r = cli(cat({"submit", "--wait"}, args));
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string parent = trim(r.out);
  r = cli({"extend", parent, "--strain", "2.5", "--wait"});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_TRUE(has(r.err, "249 snapshots")) << r.err;
  const std::string child = trim(r.out);
  r = cli({"--json", "status", child});
  ASSERT_EQ(r.code, 0) << r.all();
  EXPECT_EQ(r.json()[0]["params"]["strain"], 2.5);
  EXPECT_EQ(r.json()[0]["params"]["snapshots"], 249);
  EXPECT_EQ(r.json()[0]["state"], "done");
}
