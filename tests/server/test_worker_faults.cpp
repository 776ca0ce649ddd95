// Worker-side faults through a real daemon: a work directory that takes no writes (a tiny real tmpfs filled to
// the last byte, as --work-dir) or a worker program that has gone leave the runs queued, with the reason in
// GET /v1/health and once in the log, and the queue goes on by itself once the cause is gone, with nothing
// failed and no attempt counted. A daemon whose --wgsim cannot be executed does not start. A worker stopped by a
// SIGTERM the daemon did not send keeps its checkpoint: the run is queued again and continues from it. Something
// unusable where a run's checkpoint should be is noted in the run's record, and the run starts from step 0.
#include <gtest/gtest.h>
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <thread>

#include "test_support.h"
#include "tiny_disk.h"

using namespace wgtest;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

// The wgsim built next to this wgserverd.
fs::path built_wgsim() { return fs::path(WGSERVERD_PATH).parent_path() / ".." / "common" / "wgsim"; }

std::vector<std::string> submit(const Client& c, int runs) {
  std::vector<std::string> ids;
  for (int i = 0; i < runs; ++i) {
    auto r = c.post_json("/v1/runs", tiny_run(100 + i));
    EXPECT_EQ(r.status, 202) << r.body;
    ids.push_back(r.json()["id"]);
  }
  return ids;
}

// While workers cannot start: every run stays queued (none failed, none counted as attempted), and the health
// report says why without naming `hidden`.
void expect_waiting(const Client& c, const std::vector<std::string>& ids, const std::string& reason,
                    const std::string& hidden) {
  ASSERT_TRUE(wait_for([&] { return c.get("/v1/health").json().value("worker_start", "") == "failing"; }, 20s))
      << c.get("/v1/health").body;
  // Long enough for several retries of the back-off (1, 2, 4 s).
  std::this_thread::sleep_for(5s);
  for (const auto& id : ids) {
    const auto r = c.get("/v1/runs/" + id).json();
    EXPECT_TRUE(r["state"] == "queued" || r["state"] == "running") << r.dump();
    EXPECT_EQ(r["error"], nullptr) << r.dump();
  }
  const auto h = c.get("/v1/health");
  const auto j = h.json();
  EXPECT_EQ(j["worker_start"], "failing") << h.body;
  EXPECT_NE(j.value("worker_reason", "").find(reason), std::string::npos) << h.body;
  EXPECT_GE(j.value("worker_failed_starts", 0), 2) << "retried: " << h.body;
  EXPECT_TRUE(j.contains("worker_failing_since")) << h.body;
  EXPECT_EQ(h.body.find(hidden), std::string::npos) << "no internal path in the health report: " << h.body;
  EXPECT_EQ(c.get("/v1/runs?state=failed").json()["runs"].size(), 0u);
}

void expect_all_done(const Client& c, const std::vector<std::string>& ids) {
  for (const auto& id : ids) {
    const auto r = wait_state(c, id, {"done", "failed"}, 120s);
    EXPECT_EQ(r["state"], "done") << r.dump();
    EXPECT_EQ(r["attempts"], 1) << "a run that could not start did not count as attempted: " << r.dump();
  }
  const auto h = c.get("/v1/health").json();
  EXPECT_EQ(h["worker_start"], "ok") << h.dump();
  EXPECT_FALSE(h.contains("worker_reason")) << h.dump();
}

}  // namespace

TEST(WorkerFaults, FullWorkDirectoryKeepsRunsQueuedUntilSpaceReturns) {
  TempDir dir;
  TinyDisk disk(dir.path() / "work", 4u << 20);
  if (!disk.mounted()) GTEST_SKIP() << disk.why_not();
  Daemon d(dir, {"--workers", "2", "--work-dir", (dir.path() / "work").string()});
  d.start();
  auto c = d.client();
  ASSERT_GT(disk.fill(), 0u);
  const auto ids = submit(c, 6);
  expect_waiting(c, ids, "the work directory cannot be written", (dir.path() / "work").string());
  const std::string log = d.log();
  EXPECT_EQ(count(log, "workers cannot start"), 1u) << "logged once: " << log;

  disk.free_space();
  expect_all_done(c, ids);
  EXPECT_EQ(count(d.log(), "workers start again"), 1u) << d.log();
  EXPECT_EQ(d.terminate(), 0);
}

TEST(WorkerFaults, WorkerProgramThatGoesAwayKeepsRunsQueuedUntilItIsBack) {
  TempDir dir;
  const fs::path wgsim = dir.path() / "wgsim";
  fs::create_symlink(fs::canonical(built_wgsim()), wgsim);
  Daemon d(dir, {"--workers", "2", "--wgsim", wgsim.string()});
  d.start();
  auto c = d.client();
  fs::remove(wgsim);
  const auto ids = submit(c, 4);
  expect_waiting(c, ids, "the worker program cannot be executed", dir.path().string());

  fs::create_symlink(fs::canonical(built_wgsim()), wgsim);
  expect_all_done(c, ids);
  EXPECT_EQ(d.terminate(), 0);
}

TEST(WorkerFaults, DaemonRefusesToStartWithoutAnExecutableWorkerProgram) {
  TempDir dir;
  const fs::path not_executable = dir.path() / "wgsim-text";
  std::ofstream(not_executable) << "not a program\n";
  for (const fs::path& wgsim : {dir.path() / "nowhere" / "wgsim", not_executable, fs::path("no-such-wgsim-here")}) {
    Daemon d(dir, {"--workers", "1", "--wgsim", wgsim.string()});
    EXPECT_EQ(d.run_to_exit(), 2) << wgsim << ": " << d.log();
    EXPECT_NE(d.log().find("--wgsim"), std::string::npos) << d.log();
    EXPECT_NE(d.log().find(wgsim.string()), std::string::npos) << "names the program: " << d.log();
  }
  // Queue only (no workers): nothing is computed here, so the worker program is not needed.
  Daemon queue_only(dir, {"--workers", "0", "--wgsim", (dir.path() / "nowhere").string()}, "queue-only.db");
  queue_only.start();
  EXPECT_EQ(queue_only.terminate(), 0);
}

namespace {

// The process whose working directory is `dir` (a worker runs in its run's directory), or -1.
pid_t process_in(const fs::path& dir) {
  std::error_code ec;
  const fs::path want = fs::canonical(dir, ec);
  if (ec) return -1;
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::error_code ec2;
    if (fs::read_symlink(e.path() / "cwd", ec2) == want && !ec2) return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}

}  // namespace

TEST(WorkerFaults, WorkerStoppedFromOutsideKeepsItsCheckpointAndTheRunContinuesFromIt) {
  TempDir dir;
  const fs::path work = dir.path() / "work";
  Daemon d(dir, {"--workers", "1", "--work-dir", work.string(), "--log-level", "debug"});
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", tiny_run(7, 150)).json()["id"];
  ASSERT_TRUE(wait_for([&] { return c.get("/v1/runs/" + id).json().value("progress", 0.0) > 0.05; }, 60s));
  const pid_t worker = process_in(work / id);
  ASSERT_GT(worker, 0) << "no worker in " << (work / id);
  ASSERT_EQ(::kill(worker, SIGTERM), 0);

  const auto r = wait_state(c, id, {"done", "failed"}, 120s);
  EXPECT_EQ(r["state"], "done") << r.dump();
  EXPECT_EQ(r["attempts"], 2) << r.dump();
  const auto result = c.get("/v1/runs/" + id + "/result").json();
  ASSERT_TRUE(result.contains("resumed_at_steps")) << "continued from its checkpoint";
  EXPECT_EQ(result["resumed_at_steps"].size(), 1u);
  const std::string log = d.log();
  EXPECT_NE(log.find("stopped by a signal the daemon did not send"), std::string::npos) << log;
  EXPECT_EQ(log.find("interrupted by shutdown"), std::string::npos) << log;
  EXPECT_EQ(d.terminate(), 0);
}

TEST(WorkerFaults, UnusableCheckpointIsNotedInTheRunsRecordAndTheRunStartsFromZero) {
  TempDir dir;
  const fs::path work = dir.path() / "work";
  Daemon d(dir, {"--workers", "1", "--work-dir", work.string()});
  d.start();
  auto c = d.client();
  // A long run holds the only worker while a directory is put where the next run's checkpoint would be.
  const std::string blocker = c.post_json("/v1/runs", tiny_run(8, 5000)).json()["id"];
  ASSERT_EQ(wait_state(c, blocker, {"running"}, 60s)["state"], "running");
  const std::string id = c.post_json("/v1/runs", tiny_run(9)).json()["id"];
  const std::string plain = c.post_json("/v1/runs", tiny_run(10)).json()["id"];
  fs::create_directories(work / id / "checkpoint.bin");
  ASSERT_EQ(c.del("/v1/runs/" + blocker).status, 200);

  const auto r = wait_state(c, id, {"done", "failed"}, 120s);
  EXPECT_EQ(r["state"], "done") << r.dump();
  ASSERT_TRUE(r["note"].is_string()) << r.dump();
  const std::string note = r["note"];
  EXPECT_NE(note.find("checkpoint not used: it is a directory"), std::string::npos) << note;
  EXPECT_NE(note.find("started from step 0"), std::string::npos) << note;
  EXPECT_EQ(note.find(work.string()), std::string::npos) << "no internal path: " << note;
  EXPECT_FALSE(c.get("/v1/runs/" + id + "/result").json().contains("resumed_at_steps"));
  const auto p = wait_state(c, plain, {"done", "failed"}, 120s);
  EXPECT_EQ(p["state"], "done") << p.dump();
  EXPECT_EQ(p["note"], nullptr) << "no note without a reason: " << p.dump();
  EXPECT_EQ(d.terminate(), 0);
}
