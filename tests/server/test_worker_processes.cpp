// Local worker processes: every run is computed by a child `wgsim --job`, so a run that crashes, runs out
// of its memory or CPU-time limit, or is cancelled ends alone while the daemon carries on. The children are
// found through /proc by their working directory, <--work-dir>/<run id>.
#include <gtest/gtest.h>

#include <signal.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "test_support.h"
#include "wetgran/sanitizers.h"

using namespace wgtest;
using namespace std::chrono_literals;

namespace {

// The workers' directory of a test's daemon.
std::string work_dir(const TempDir& dir) { return dir.file("work"); }

// The pid of the worker computing run `id` in `work`, or -1.
pid_t worker_pid(const std::string& work, const std::string& id) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path want = fs::weakly_canonical(fs::path(work) / id, ec);
  for (const auto& e : fs::directory_iterator("/proc", ec)) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::error_code ec2;
    const fs::path cwd = fs::read_symlink(e.path() / "cwd", ec2);
    if (ec2 || cwd != want) continue;
    std::ifstream cmd(e.path() / "cmdline");
    std::string argv0;
    std::getline(cmd, argv0, '\0');
    if (argv0.find("wgsim") != std::string::npos) return static_cast<pid_t>(std::stol(name));
  }
  return -1;
}

bool process_gone(pid_t pid) {
  if (::kill(pid, 0) != 0) return true;
  std::ifstream st("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  std::getline(st, line);
  const auto close = line.rfind(')');
  return close != std::string::npos && line.size() > close + 2 && line[close + 2] == 'Z';  // a zombie is gone
}

// A run whose set-up (packing ~100,000 disks) alone takes seconds.
nlohmann::json slow_setup_run() {
  return {{"phi", 0.8}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", 350}, {"strain", 1}, {"strain_skip", 0.5},
          {"snapshots", 2}};
}

}  // namespace

TEST(WorkerProcesses, ACrashingRunFailsAloneWithTheSignalAndTheDaemonCarriesOn) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2", "--work-dir", work_dir(dir)});
  d.start();
  auto c = d.client();
  const std::string victim = c.post_json("/v1/runs", tiny_run(1, 200)).json()["id"];
  const std::string other = c.post_json("/v1/runs", tiny_run(2, 20)).json()["id"];
  pid_t pid = -1;
  ASSERT_TRUE(wait_for([&] { return (pid = worker_pid(work_dir(dir), victim)) > 0; }, 30s)) << d.log();
  // Under ASan the worker's own SEGV handler takes the signal and reports first: kill it outright there.
  const int sig = wetgran::kAddressSanitizer ? SIGKILL : SIGSEGV;
  ASSERT_EQ(::kill(pid, sig), 0);
  auto rec = wait_state(c, victim, {"done", "failed", "queued"}, 30s);
  ASSERT_EQ(rec["state"], "failed") << rec.dump();
  const std::string expected = sig == SIGSEGV ? "signal 11 (SIGSEGV)" : "signal 9 (SIGKILL)";
  EXPECT_NE(rec["error"].get<std::string>().find(expected), std::string::npos) << rec.dump();
  EXPECT_TRUE(d.alive());
  EXPECT_EQ(wait_state(c, other, {"done", "failed"}, 60s)["state"], "done");
  const std::string after = c.post_json("/v1/runs", tiny_run(3)).json()["id"];
  EXPECT_EQ(wait_state(c, after, {"done", "failed"}, 60s)["state"], "done");
  EXPECT_EQ(c.get("/v1/health").status, 200);
  // Failed, not retried: it stays failed after a restart.
  EXPECT_EQ(d.terminate(), 0);
  Daemon again(dir, {"--workers", "0"});
  again.start();
  EXPECT_EQ(again.client().get("/v1/runs/" + victim).json()["state"], "failed");
}

TEST(WorkerProcesses, CancelKillsTheWorkerAtOnceEvenDuringSetUp) {
  TempDir dir;
  Daemon d(dir, {"--workers", "1", "--work-dir", work_dir(dir)});
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", slow_setup_run()).json()["id"];
  pid_t pid = -1;
  ASSERT_TRUE(wait_for([&] { return (pid = worker_pid(work_dir(dir), id)) > 0; }, 30s)) << d.log();
  EXPECT_DOUBLE_EQ(c.get("/v1/runs/" + id).json()["progress"].get<double>(), 0.0);  // still setting up
  ASSERT_EQ(c.del("/v1/runs/" + id).status, 200);
  EXPECT_TRUE(wait_for([&] { return process_gone(pid); }, 2s)) << "worker " << pid << " still alive";
  EXPECT_EQ(wait_state(c, id, {"cancelled"}, 5s)["state"], "cancelled");
  // The slot is free again.
  const std::string next = c.post_json("/v1/runs", tiny_run(4)).json()["id"];
  EXPECT_EQ(wait_state(c, next, {"done", "failed"}, 60s)["state"], "done");
}

TEST(WorkerProcesses, SigtermStopsTheDaemonWithinSecondsAndRequeuesWhatRan) {
  TempDir dir;
  std::string id;
  pid_t pid = -1;
  {
    Daemon d(dir, {"--workers", "1", "--work-dir", work_dir(dir)});
    d.start();
    auto c = d.client();
    id = c.post_json("/v1/runs", slow_setup_run()).json()["id"];
    ASSERT_TRUE(wait_for([&] { return (pid = worker_pid(work_dir(dir), id)) > 0; }, 30s)) << d.log();
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(d.terminate(std::chrono::seconds(5)), 0) << d.log();
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 5s);
    EXPECT_TRUE(process_gone(pid));
  }
  Daemon d(dir, {"--workers", "0", "--work-dir", work_dir(dir)});
  d.start();
  EXPECT_EQ(d.client().get("/v1/runs/" + id).json()["state"], "queued");
}

TEST(WorkerProcesses, KillNineOfTheDaemonLeavesNoWorkerBehind) {
  TempDir dir;
  Daemon d(dir, {"--workers", "1", "--work-dir", work_dir(dir)});
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", slow_setup_run()).json()["id"];
  pid_t pid = -1;
  ASSERT_TRUE(wait_for([&] { return (pid = worker_pid(work_dir(dir), id)) > 0; }, 30s)) << d.log();
  d.kill9();
  EXPECT_TRUE(wait_for([&] { return process_gone(pid); }, 2s)) << "orphaned worker " << pid;
}

TEST(WorkerProcesses, AMemoryBlowUpFailsTheRunWithTheLimit) {
  if (wetgran::kAddressSanitizer) GTEST_SKIP() << "sanitizer build: workers run without an address-space limit";
  TempDir dir;
  Daemon d(dir, {"--workers", "1", "--work-dir", work_dir(dir), "--worker-memory", "96"});
  d.start();
  auto c = d.client();
  nlohmann::json big = slow_setup_run();
  big["L"] = 1000;     // about a million disks: far more than 96 MiB
  big["frame"] = false;  // its frame alone would be over the result-size limit of admission
  const std::string id = c.post_json("/v1/runs", big).json()["id"];
  auto rec = wait_state(c, id, {"done", "failed"}, 60s);
  ASSERT_EQ(rec["state"], "failed") << rec.dump();
  EXPECT_NE(rec["error"].get<std::string>().find("memory limit of 96 MiB"), std::string::npos) << rec.dump();
  EXPECT_TRUE(d.alive());
}

TEST(WorkerProcesses, ARunBeyondItsCpuTimeLimitFailsWithTheLimit) {
  TempDir dir;
  Daemon d(dir,
           {"--workers", "1", "--work-dir", work_dir(dir), "--worker-cpu-min", "1", "--worker-cpu-factor", "0.001"});
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", tiny_run(5, 2000)).json()["id"];
  auto rec = wait_state(c, id, {"done", "failed"}, 60s);
  ASSERT_EQ(rec["state"], "failed") << rec.dump();
  EXPECT_NE(rec["error"].get<std::string>().find("CPU-time limit of 1 s"), std::string::npos) << rec.dump();
}

TEST(WorkerProcesses, ARelativeWorkerPathIsTakenFromTheDaemonsWorkingDirectory) {
  // Workers run in their own directories: "--wgsim ../common/wgsim" must still find the program.
  namespace fs = std::filesystem;
  const fs::path wgsim = fs::path(WGSERVERD_PATH).parent_path().parent_path() / "common" / "wgsim";
  const fs::path relative = fs::relative(wgsim, fs::current_path());
  ASSERT_TRUE(relative.has_parent_path() && relative.is_relative()) << relative;
  TempDir dir;
  Daemon d(dir, {"--workers", "1", "--wgsim", relative.string()});
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", tiny_run(3)).json()["id"];
  const auto rec = wait_state(c, id, {"done", "failed"});
  EXPECT_EQ(rec["state"], "done") << rec.dump() << d.log();
}
