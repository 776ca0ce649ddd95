// Admission control: runs and sweeps the cost model judges too large for this daemon are refused with 422
// before anything is stored, and the estimate gives an ETA before a run has measured progress.
#include <gtest/gtest.h>

#include "test_support.h"

using namespace wgtest;
using namespace std::chrono_literals;

namespace {

int stored_runs(const Client& c) { return static_cast<int>(c.get("/v1/runs").json()["runs"].size()); }

}  // namespace

TEST(Admission, RunsBeyondTheCpuOrMemoryLimitAreRefusedWithTheEstimateAndNothingIsStored) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0", "--max-run-memory", "256"});
  d.start();
  auto c = d.client();
  // The hostile-user run: L 2000, 100,000 snapshots, strain 1e6.
  auto r = c.post_json("/v1/runs", {{"phi", 0.7}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", 2000},
                                    {"strain", 1e6}, {"strain_skip", 1}, {"snapshots", 100000}});
  ASSERT_EQ(r.status, 422) << r.body;
  const std::string detail = r.json()["detail"];
  EXPECT_NE(detail.find("estimated"), std::string::npos) << detail;
  EXPECT_NE(detail.find("--max-run-cpu"), std::string::npos) << detail;
  EXPECT_EQ(r.json()["field"], "strain");
  // Cheap in CPU but too large for 256 MiB.
  r = c.post_json("/v1/runs", {{"phi", 0.7}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", 1500}, {"strain", 0.01},
                               {"strain_skip", 0}, {"snapshots", 1}});
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_NE(r.json()["detail"].get<std::string>().find("--max-run-memory"), std::string::npos) << r.body;
  EXPECT_EQ(r.json()["field"], "L");
  EXPECT_EQ(stored_runs(c), 0);
  // Ordinary runs are admitted.
  EXPECT_EQ(c.post_json("/v1/runs", tiny_run(1)).status, 202);
  EXPECT_EQ(c.post_json("/v1/runs", {{"phi", 0.78}, {"eps", 0.05}, {"shear_rate", 0.01}, {"L", 20}}).status, 202);
}

TEST(Admission, ARunWhoseResultWouldBeTooLargeIsRefusedNamingSnapshotsOrFrame) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  // 100,000 snapshots at L = 8: a second of CPU time, but a result of about 180 MB.
  auto r = c.post_json("/v1/runs", {{"phi", 0.7}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", 8}, {"strain", 10},
                                    {"strain_skip", 0}, {"snapshots", 100000}});
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "snapshots") << r.body;
  EXPECT_NE(r.json()["detail"].get<std::string>().find("--max-result-size"), std::string::npos) << r.body;
  EXPECT_NE(r.json()["allowed"].get<std::string>().find("32 MiB"), std::string::npos) << r.body;
  // The same run in a sweep is refused alike.
  r = c.post_json("/v1/sweeps", {{"phi", {0.7}}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", 8}, {"strain", 10},
                                 {"strain_skip", 0}, {"snapshots", 100000}});
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "snapshots") << r.body;
  EXPECT_EQ(stored_runs(c), 0);
  // Without profiles and windows the snapshots are under half the size: 30,000 fit (23 MB).
  EXPECT_EQ(c.post_json("/v1/runs", {{"phi", 0.7}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", 8}, {"strain", 10},
                                     {"strain_skip", 0}, {"snapshots", 30000}, {"profiles", false},
                                     {"window", false}})
                .status,
            202);
}

TEST(Admission, AFrameLargerThanTheResultLimitIsRefusedNamingFrame) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0", "--max-result-size", "1"});
  d.start();
  auto c = d.client();
  // L = 200: about 35,000 disks, a frame of several MB.
  auto r = c.post_json("/v1/runs", {{"phi", 0.7}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", 200}, {"strain", 0.01},
                                    {"strain_skip", 0}, {"snapshots", 2}});
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "frame") << r.body;
  EXPECT_NE(r.json()["allowed"].get<std::string>().find("1 MiB"), std::string::npos) << r.body;
  EXPECT_EQ(c.post_json("/v1/runs", {{"phi", 0.7}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", 200}, {"strain", 0.01},
                                     {"strain_skip", 0}, {"snapshots", 2}, {"frame", false}})
                .status,
            202);
}

TEST(Admission, ARunLimitOfOneSecondRefusesAPaperRun) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0", "--max-run-cpu", "1"});
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/runs", {{"phi", 0.78}, {"eps", 0.05}, {"shear_rate", 0.01}, {"L", 20}});
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_NE(r.json()["allowed"].get<std::string>().find("at most 1 CPU-seconds"), std::string::npos) << r.body;
  EXPECT_EQ(c.post_json("/v1/runs", tiny_run(1)).status, 202);
}

TEST(Admission, SweepsBeyondTheRunCountOrCpuLimitAreRefused) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0", "--max-sweep-cpu", "5"});
  d.start();
  auto c = d.client();
  // 50,000 runs at L 2000: refused by the count before the grid is expanded.
  nlohmann::json big = {
      {"phi", {0.6, 0.65, 0.7, 0.75, 0.8}}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", 2000}, {"seeds", 10000}};
  auto r = c.post_json("/v1/sweeps", big);
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_NE(r.json()["detail"].get<std::string>().find("--max-sweep-runs"), std::string::npos) << r.body;
  // Twenty paper-length runs: each is admitted alone, together they exceed 5 CPU-seconds.
  nlohmann::json many = {{"phi", 0.78}, {"eps", 0.05}, {"shear_rate", 0.01}, {"L", 20}, {"seeds", 20}};
  r = c.post_json("/v1/sweeps", many);
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_NE(r.json()["detail"].get<std::string>().find("--max-sweep-cpu"), std::string::npos) << r.body;
  EXPECT_EQ(stored_runs(c), 0);
  nlohmann::json small = tiny_run(1);
  small.erase("seed");
  small["seeds"] = 3;
  EXPECT_EQ(c.post_json("/v1/sweeps", small).status, 202);
}

TEST(Admission, TheEstimateGivesAnEtaBeforeTheRunHasProgress) {
  TempDir dir;
  Daemon d(dir, {"--workers", "1"});
  d.start();
  auto c = d.client();
  // Its set-up (packing ~100,000 disks) takes seconds, during which progress stays 0.
  const std::string id = c.post_json("/v1/runs", {{"phi", 0.8}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", 350},
                                                  {"strain", 1}, {"strain_skip", 0.5}, {"snapshots", 2}})
                             .json()["id"];
  nlohmann::json rec;
  ASSERT_TRUE(wait_for([&] { return (rec = c.get("/v1/runs/" + id).json())["state"] == "running"; }, 10s));
  EXPECT_EQ(rec["progress"], 0.0);
  ASSERT_TRUE(rec["eta_seconds"].is_number()) << rec.dump();
  EXPECT_GT(rec["eta_seconds"].get<double>(), 1.0) << rec.dump();
  EXPECT_EQ(c.del("/v1/runs/" + id).status, 200);
}
