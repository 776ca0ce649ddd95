// Checkpoints across crashes and shutdowns: a run whose daemon is killed with kill -9 continues, after the
// restart, from the checkpoint its worker left in the run's directory; a run whose daemon stops with SIGTERM
// continues from the checkpoint its worker wrote on SIGTERM. Either way its result equals the uninterrupted
// run's (timings and resumed_at_steps aside). A worker killed by someone else fails its run, as any crashed
// worker does.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>

#include "test_support.h"

using namespace wgtest;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

// A run of a few seconds: long enough for several checkpoints at --checkpoint-every 0.2.
nlohmann::json long_run() { return tiny_run(7, 200); }

nlohmann::json without_timings(nlohmann::json result) {
  for (const char* k : {"cpu_seconds", "wall_seconds", "resumed_at_steps", "provenance"}) result.erase(k);
  return result;
}

// long_run() made uninterrupted and without checkpoints in a store of its own, without its timings: what a
// resumed run's result must equal.
nlohmann::json uninterrupted_result() {
  TempDir other;
  Daemon d(other, {"--workers", "1", "--checkpoint-every", "0"});
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", long_run()).json()["id"];
  EXPECT_EQ(wait_state(c, id, {"done", "failed"}, 120s)["state"], "done");
  const auto result = c.get("/v1/runs/" + id + "/result").json();
  EXPECT_FALSE(result.contains("resumed_at_steps"));
  return without_timings(result);
}

// The pid of the process whose working directory is `dir` (the run's wgsim worker), or -1.
pid_t process_in(const fs::path& dir) {
  std::error_code ec;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::error_code ec2;
    if (fs::read_symlink(e.path() / "cwd", ec2) == dir) return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}

}  // namespace

TEST(CheckpointResume, KillNineThenRestartContinuesFromTheCheckpointWithTheSameResult) {
  TempDir dir;
  const fs::path work = dir.path() / "work";
  const std::vector<std::string> args = {"--workers", "1", "--checkpoint-every", "0.2", "--work-dir", work.string()};
  std::string id;
  fs::path checkpoint;
  {
    Daemon d(dir, args);
    d.start();
    auto c = d.client();
    id = c.post_json("/v1/runs", long_run()).json()["id"];
    checkpoint = work / id / "checkpoint.bin";
    ASSERT_TRUE(wait_for([&] { return fs::exists(checkpoint); }, 60s)) << d.log();
    ASSERT_EQ(c.get("/v1/runs/" + id).json()["state"], "running");
    d.kill9();
  }
  // The worker died with the daemon; the next daemon keeps the checkpoint and continues from it.
  ASSERT_TRUE(fs::exists(checkpoint));
  nlohmann::json resumed;
  {
    Daemon d(dir, args);
    d.start();
    auto c = d.client();
    auto r = wait_state(c, id, {"done", "failed"}, 120s);
    ASSERT_EQ(r["state"], "done") << r.dump();
    EXPECT_EQ(r["attempts"], 2);
    auto res = c.get("/v1/runs/" + id + "/result");
    ASSERT_EQ(res.status, 200);
    resumed = res.json();
    EXPECT_EQ(d.terminate(), 0);
  }
  ASSERT_TRUE(resumed.contains("resumed_at_steps")) << "the run started again from step 0";
  ASSERT_EQ(resumed["resumed_at_steps"].size(), 1u);
  EXPECT_GT(resumed["resumed_at_steps"][0].get<long long>(), 0);
  EXPECT_LT(resumed["resumed_at_steps"][0].get<long long>(), resumed["steps"].get<long long>());
  EXPECT_FALSE(fs::exists(work / id)) << "a finished run's directory goes";

  EXPECT_EQ(without_timings(resumed), uninterrupted_result());
}

// With checkpoints far apart (none written while the run computes), the only checkpoint is the one wgsim writes
// on the SIGTERM the stopping daemon sends: the next daemon continues from it, at or after the last progress
// the first daemon reported, so the restart loses no computed steps.
TEST(CheckpointResume, SigtermKeepsTheCheckpointAndTheNextDaemonContinuesFromIt) {
  TempDir dir;
  const fs::path work = dir.path() / "work";
  const std::vector<std::string> args = {"--workers", "1", "--checkpoint-every", "1000", "--work-dir", work.string()};
  std::string id;
  long long step_seen = 0;
  {
    Daemon d(dir, args);
    d.start();
    auto c = d.client();
    id = c.post_json("/v1/runs", long_run()).json()["id"];
    ASSERT_TRUE(wait_for([&] { return c.get("/v1/runs/" + id).json()["progress"].get<double>() > 0.2; }, 60s))
        << d.log();
    ASSERT_FALSE(fs::exists(work / id / "checkpoint.bin")) << "no periodic checkpoint yet";
    const auto progress = nlohmann::json::parse(std::ifstream(work / id / "progress.json"));
    step_seen = progress["step"].get<long long>();
    EXPECT_EQ(d.terminate(), 0) << d.log();
    EXPECT_NE(d.log().find("worker interrupted, its checkpoint kept"), std::string::npos) << d.log();
  }
  ASSERT_TRUE(fs::exists(work / id / "checkpoint.bin")) << "the SIGTERM checkpoint stays in the run's directory";
  nlohmann::json resumed;
  {
    Daemon d(dir, args);
    d.start();
    auto c = d.client();
    auto r = wait_state(c, id, {"done", "failed"}, 120s);
    ASSERT_EQ(r["state"], "done") << r.dump();
    resumed = c.get("/v1/runs/" + id + "/result").json();
    EXPECT_EQ(d.terminate(), 0);
  }
  ASSERT_TRUE(resumed.contains("resumed_at_steps")) << "the run started again from step 0";
  ASSERT_EQ(resumed["resumed_at_steps"].size(), 1u);
  EXPECT_GE(resumed["resumed_at_steps"][0].get<long long>(), step_seen);
  EXPECT_LT(resumed["resumed_at_steps"][0].get<long long>(), resumed["steps"].get<long long>());
  EXPECT_FALSE(fs::exists(work / id)) << "a finished run's directory goes";

  EXPECT_EQ(without_timings(resumed), uninterrupted_result());
}

TEST(CheckpointResume, RestartKeepsOnlyCheckpointsInLeftoverRunDirectories) {
  TempDir dir;
  const fs::path work = dir.path() / "work";
  const fs::path with = work / "0123456789abcdef", without = work / "fedcba9876543210", mine = work / "notes";
  for (const auto& p : {with, without, mine}) fs::create_directories(p);
  for (const auto& p : {with / "checkpoint.bin", with / "result.json", with / "worker.log", without / "job.json",
                        mine / "keep.txt"})
    std::ofstream(p) << "x";
  Daemon d(dir, {"--workers", "1", "--work-dir", work.string()});
  d.start();
  EXPECT_TRUE(fs::exists(with / "checkpoint.bin"));
  EXPECT_FALSE(fs::exists(with / "result.json"));
  EXPECT_FALSE(fs::exists(with / "worker.log"));
  EXPECT_FALSE(fs::exists(without));
  EXPECT_TRUE(fs::exists(mine / "keep.txt"));  // not a run id: not the daemon's
  EXPECT_EQ(d.terminate(), 0);
}

TEST(CheckpointResume, WorkerKilledBySomeoneElseFailsItsRun) {
  TempDir dir;
  const fs::path work = dir.path() / "work";
  Daemon d(dir, {"--workers", "1", "--checkpoint-every", "0.2", "--work-dir", work.string()});
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", long_run()).json()["id"];
  const fs::path run_dir = work / id;
  ASSERT_TRUE(wait_for([&] { return fs::exists(run_dir / "checkpoint.bin"); }, 60s)) << d.log();
  pid_t worker = -1;
  ASSERT_TRUE(wait_for([&] { return (worker = process_in(fs::canonical(run_dir))) > 0; }, 10s));
  ASSERT_EQ(::kill(worker, SIGKILL), 0);
  auto r = wait_state(c, id, {"done", "failed"}, 60s);
  EXPECT_EQ(r["state"], "failed") << r.dump();
  EXPECT_NE(r.dump().find("SIGKILL"), std::string::npos) << r.dump();
  EXPECT_FALSE(fs::exists(run_dir)) << "a failed run's directory goes, checkpoint and all";
  EXPECT_EQ(d.terminate(), 0);
}
