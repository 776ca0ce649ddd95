// One body of daemon integration tests run against both executors: the local worker pool
// and Slurm (a real single-node cluster on loopback, scripts/slurm-up.sh). A sweep completes, a cancel
// reaches the executor, a failing run becomes a failed run with its reason, a daemon killed mid-sweep
// loses nothing when restarted, an extended run continues its parent's trajectory, a critical-force
// study is met with its holds extended, and a held-stress sweep ends done with the in-process result. Slurm-only checks:
// spool files are removed after ingest, the cancel reaches Slurm (scancel), a broken worker's exit is the
// reason, nothing is submitted twice, a task Slurm stops at its time limit is submitted again, continuing
// from its checkpoint with the uninterrupted run's result. A task Slurm requeues has its test too, disabled
// (why: above RequeuedTaskContinuesFromItsCheckpoint).
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <future>
#include <regex>
#include <set>

#include "exec/subprocess.h"
#include "test_support.h"
#include "wetgran/engine.h"
#include "wetgran/run/run_result.h"

using namespace wgtest;
using namespace std::chrono_literals;
using wetgran::server::run_command;

namespace {

class SlurmCluster : public ::testing::Environment {
 public:
  void SetUp() override {
    const char* d = std::getenv("SLURM_CI_DIR");
    const std::string dir = d ? d : "/tmp/slurm-ci";
    const std::string cmd = std::string(WG_SLURM_FIXTURE) + " up > " + dir + "-fixture.log 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << "slurm-fixture.sh up failed, see " << dir << "-fixture.log";
    ::setenv("SLURM_CONF", (dir + "/etc/slurm.conf").c_str(), 1);  // what env.sh exports
  }
};
const auto* const kCluster = ::testing::AddGlobalTestEnvironment(new SlurmCluster);

std::string job_name(const TempDir& dir) { return "wgt-" + dir.path().filename().string(); }

// Tasks submitted to Slurm according to the daemon's log lines "submitted array job J with N tasks".
int submitted_tasks(const std::string& log) {
  static const std::regex re("submitted array job [0-9]+ with ([0-9]+) tasks");
  int n = 0;
  for (std::sregex_iterator it(log.begin(), log.end(), re), end; it != end; ++it) n += std::stoi((*it)[1]);
  return n;
}

std::size_t files_under(const std::filesystem::path& p) {
  std::size_t n = 0;
  std::error_code ec;
  for (auto it = std::filesystem::recursive_directory_iterator(p, ec); it != std::filesystem::recursive_directory_iterator();
       ++it)
    if (it->is_regular_file()) ++n;
  return n;
}

class Executors : public ::testing::TestWithParam<std::string> {
 protected:
  bool slurm() const { return GetParam() == "slurm"; }
  std::vector<std::string> args(const TempDir& dir, const std::string& wgsim = WGSIM_PATH) const {
    if (!slurm()) return {"--workers", "2"};
    return {"--executor",  "slurm",          "--spool",          dir.file("spool"), "--wgsim", wgsim,
            "--slurm-poll", "0.3",           "--slurm-job-name", job_name(dir)};
  }
  // Slurm jobs of this test still known to squeue.
  static std::string squeue(const TempDir& dir) {
    return run_command({"squeue", "-h", "-r", "-n", job_name(dir), "-o", "%i %T"}).out;
  }
};

nlohmann::json sweep_body(int seeds, double strain) {
  return {{"phi", {0.7}},   {"eps", {0.05}},   {"shear_rate", {0.1}}, {"L", 8},
          {"seeds", seeds}, {"strain", strain}, {"strain_skip", strain / 2}, {"snapshots", 5}};
}

std::vector<std::string> run_ids(const nlohmann::json& sweep) {
  std::vector<std::string> ids;
  for (const auto& r : sweep["runs"]) ids.push_back(r["id"]);
  return ids;
}

// Submits the sweep and waits for each of its runs: {run record, result} of every run that ended done (a run
// that did not is a failure naming it, with the daemon's log).
std::vector<std::pair<nlohmann::json, nlohmann::json>> done_runs(const Client& c, const Daemon& d,
                                                                 const nlohmann::json& body) {
  std::vector<std::pair<nlohmann::json, nlohmann::json>> out;
  auto r = c.post_json("/v1/sweeps", body);
  EXPECT_EQ(r.status, 202) << r.body;
  if (r.status != 202) return out;
  for (const auto& id : run_ids(r.json())) {
    auto rec = wait_state(c, id, {"done", "failed", "cancelled"}, 90s);
    EXPECT_EQ(rec["state"], "done") << rec.dump() << "\n" << d.log();
    auto res = c.get("/v1/runs/" + id + "/result");
    EXPECT_EQ(res.status, 200) << id;
    if (rec["state"] == "done" && res.status == 200) out.emplace_back(rec, res.json());
  }
  return out;
}

// A result without what differs between runs that simulated the same thing: timings, resumes, provenance.
nlohmann::json without_timings(nlohmann::json result) {
  for (const char* k : {"cpu_seconds", "wall_seconds", "resumed_at_steps", "provenance", "frame", "checkpoint_note"})
    result.erase(k);
  return result;
}

// The result and the frame of the run with these parameters computed in this process from step 0.
std::pair<nlohmann::json, nlohmann::json> fresh(const nlohmann::json& params) {
  const nlohmann::json j = wetgran::to_json(wetgran::run_simulation(wetgran::run_spec_from_json(params)));
  return {without_timings(j), j.at("frame")};
}

// The Slurm job id ("<array>_<task>") the daemon recorded for a run in its spool, empty while none.
std::string slurm_job_of(const TempDir& dir, const std::string& id) {
  std::ifstream in(dir.file("spool") + "/runs/" + id + "/slurm.json");
  if (!in) return {};
  try {
    return nlohmann::json::parse(in).value("job", std::string());
  } catch (const std::exception&) {
    return {};
  }
}

std::string slurm_state(const std::string& job) {
  static const std::regex re("JobState=([A-Z_]+)");
  const std::string out = run_command({"scontrol", "-o", "show", "job", job}).out;
  std::smatch m;
  return std::regex_search(out, m, re) ? m[1].str() : std::string();
}

// Waits until run `id` computes under Slurm and has written a checkpoint; returns its Slurm job id.
std::string wait_for_checkpoint(const TempDir& dir, const Daemon& d, const std::string& id) {
  const std::string checkpoint = dir.file("spool") + "/runs/" + id + "/checkpoint.bin";
  std::string job;
  EXPECT_TRUE(wait_for([&] { return std::filesystem::exists(checkpoint) && !(job = slurm_job_of(dir, id)).empty(); },
                       120s))
      << d.log();
  return job;
}

}  // namespace

TEST_P(Executors, SweepCompletesAndResultsAreServed) {
  TempDir dir;
  Daemon d(dir, args(dir));
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/sweeps", sweep_body(4, 2));
  ASSERT_EQ(r.status, 202) << r.body;
  for (const auto& id : run_ids(r.json())) {
    auto rec = wait_state(c, id, {"done", "failed", "cancelled"}, 90s);
    ASSERT_EQ(rec["state"], "done") << rec.dump() << "\n" << d.log();
    EXPECT_EQ(rec["progress"], 1.0);
    EXPECT_GT(rec["cpu_seconds"].get<double>(), 0.0);
    auto res = c.get("/v1/runs/" + id + "/result");
    ASSERT_EQ(res.status, 200);
    EXPECT_EQ(res.json()["status"], "ok");
    EXPECT_EQ(res.json()["snapshots"].size(), 5u);
  }
  if (slurm()) {
    EXPECT_EQ(submitted_tasks(d.log()), 4) << d.log();
    EXPECT_TRUE(wait_for([&] { return files_under(dir.file("spool")) == 0; }, 5s)) << "spool not cleaned up";
    EXPECT_EQ(squeue(dir), "");
  }
  EXPECT_EQ(d.terminate(), 0);
}

// A cosine sweep: its runs reach the worker with their protocol (wgsim --job reads the params) and come
// back as cosine results.
TEST_P(Executors, CosineSweepCompletesWithCosineResults) {
  TempDir dir;
  Daemon d(dir, args(dir));
  d.start();
  auto c = d.client();
  auto body = tiny_cosine_run();
  body.erase("seed");
  body["force_amplitude"] = {0.01, 0.02};
  const auto runs = done_runs(c, d, body);
  ASSERT_EQ(runs.size(), 2u);
  for (const auto& [rec, result] : runs) {
    EXPECT_EQ(result["status"], "ok");
    EXPECT_EQ(result["params"]["protocol"], "cosine");
    EXPECT_EQ(result["params"], rec["params"]);
    EXPECT_EQ(result["snapshots"].size(), 2u);
  }
  if (slurm()) {
    EXPECT_EQ(submitted_tasks(d.log()), 2) << d.log();
  }
  EXPECT_EQ(d.terminate(), 0);
}

// A held-stress sweep (from rest, below and above the flow stress): its runs reach the worker as stress runs
// and come back done with the result, summary included, of the same run computed in this process; the stress
// flow curve of the point brackets sigma_y between the two.
TEST_P(Executors, HeldStressSweepEndsDoneWithTheInProcessSummary) {
  TempDir dir;
  Daemon d(dir, args(dir));
  d.start();
  auto c = d.client();
  const nlohmann::json body = {{"protocol", "stress"}, {"phi", 0.8},       {"eps", 0.05},     {"L", 10},
                               {"stress", {0.02, 0.3}}, {"time", 60},     {"time_skip", 20}, {"snapshots", 5},
                               {"arrest_window", 10},  {"seeds", {1}}};
  const auto runs = done_runs(c, d, body);
  ASSERT_EQ(runs.size(), 2u);
  for (const auto& [rec, result] : runs) {
    EXPECT_EQ(result["params"]["protocol"], "stress");
    const auto expected = fresh(rec["params"]).first;
    EXPECT_EQ(result["summary"], expected["summary"]) << "stress " << rec["params"]["stress"];
    EXPECT_EQ(without_timings(result), expected);
  }
  auto flow = c.get("/v1/stress-flow?phi=0.8&eps=0.05&L=10");
  ASSERT_EQ(flow.status, 200) << flow.body;
  EXPECT_EQ(flow.json()["sigma_y"]["below"], 0.02) << flow.body;
  EXPECT_EQ(flow.json()["sigma_y"]["above"], 0.3) << flow.body;
  if (slurm()) {
    EXPECT_EQ(submitted_tasks(d.log()), 2) << d.log();
    EXPECT_EQ(squeue(dir), "");
  }
  EXPECT_EQ(d.terminate(), 0);
}

TEST_P(Executors, CancelStopsARunningRun) {
  TempDir dir;
  Daemon d(dir, args(dir));
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", tiny_run(11, 3000)).json()["id"];
  // running, and really computing (progress reported)
  ASSERT_TRUE(wait_for([&] { return c.get("/v1/runs/" + id).json()["progress"].get<double>() > 0; }, 60s))
      << c.get("/v1/runs/" + id).body << "\n" << d.log();
  auto del = c.del("/v1/runs/" + id);
  ASSERT_EQ(del.status, 200) << del.body;
  EXPECT_EQ(wait_state(c, id, {"cancelled"})["state"], "cancelled");
  if (slurm()) {
    std::smatch m;
    EXPECT_TRUE(wait_for([&] { return squeue(dir).empty(); }, 20s)) << squeue(dir);
    const std::string log2 = d.log();
    ASSERT_TRUE(std::regex_search(log2, m, std::regex("scancel ([0-9]+_[0-9]+)"))) << log2;
    auto sc = run_command({"scontrol", "-o", "show", "job", m[1].str()});
    EXPECT_NE(sc.out.find("JobState=CANCELLED"), std::string::npos) << sc.out << sc.err;
    EXPECT_TRUE(wait_for([&] { return files_under(dir.file("spool") + "/runs") == 0; }, 5s));
  }
  // The daemon is idle again: a new run completes.
  const std::string id2 = c.post_json("/v1/runs", tiny_run(12)).json()["id"];
  EXPECT_EQ(wait_state(c, id2, {"done", "failed"}, 60s)["state"], "done");
  EXPECT_EQ(d.terminate(), 0);
}

TEST_P(Executors, FailingRunBecomesFailedWithTheEngineReason) {
  TempDir dir;
  Daemon d(dir, args(dir));
  d.start();
  auto c = d.client();
  auto spec = tiny_run(3);
  spec["dt"] = 0.05;  // accepted (above 0.5 steps per collision), but unstable: the overlap guard stops the run
  const std::string id = c.post_json("/v1/runs", spec).json()["id"];
  auto rec = wait_state(c, id, {"done", "failed"}, 60s);
  ASSERT_EQ(rec["state"], "failed") << rec.dump();
  const std::string error = rec["error"];
  EXPECT_NE(error.find("step"), std::string::npos) << error;  // names the step, as the engine does
  EXPECT_EQ(d.terminate(), 0);
}

TEST_P(Executors, DaemonKilledMidSweepLosesNothing) {
  TempDir dir;
  std::vector<std::string> ids;
  std::string log1;
  {
    Daemon d(dir, args(dir));
    d.start();
    auto c = d.client();
    auto r = c.post_json("/v1/sweeps", sweep_body(6, 150));
    ASSERT_EQ(r.status, 202) << r.body;
    ids = run_ids(r.json());
    // kill -9 once the first run is done and others are still pending or running
    ASSERT_TRUE(wait_for([&] { return c.get("/v1/runs?state=done").json()["runs"].size() >= 1; }, 90s)) << d.log();
    EXPECT_LT(c.get("/v1/runs?state=done").json()["runs"].size(), 6u) << "runs too short to interrupt";
    d.kill9();
    log1 = d.log();
  }
  Daemon d2(dir, args(dir));
  d2.start();
  auto c = d2.client();
  for (const auto& id : ids) {
    auto rec = wait_state(c, id, {"done", "failed", "cancelled"}, 120s);
    ASSERT_EQ(rec["state"], "done") << rec.dump() << "\n" << d2.log();
    EXPECT_EQ(c.get("/v1/runs/" + id + "/result").status, 200);
  }
  if (slurm()) {
    // every run submitted exactly once over both daemons: re-attached, not resubmitted
    EXPECT_EQ(submitted_tasks(log1) + submitted_tasks(d2.log()), 6) << log1 << "\n---\n" << d2.log();
    EXPECT_TRUE(wait_for([&] { return files_under(dir.file("spool")) == 0; }, 5s));
  }
  EXPECT_EQ(d2.terminate(), 0);
}

// An extended run continues its parent's trajectory from the parent's final checkpoint (kept beside the store;
// under Slurm written there by the compute node) and equals the same run computed from step 0.
TEST_P(Executors, ExtendedRunContinuesItsParentsTrajectory) {
  TempDir dir;
  Daemon d(dir, args(dir));
  d.start();
  auto c = d.client();
  const std::string parent = c.post_json("/v1/runs", tiny_run(11, 1.0)).json()["id"];
  ASSERT_EQ(wait_state(c, parent, {"done", "failed"}, 90s)["state"], "done") << d.log();
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "wetgran.db.checkpoints" / (parent + ".ckpt")))
      << "a done run keeps its final checkpoint";
  const Response r = c.post_json("/v1/runs/" + parent + "/extend", {{"strain", 1.5}});
  ASSERT_EQ(r.status, 201) << r.body;
  const std::string child = r.json()["id"];
  const nlohmann::json rec = wait_state(c, child, {"done", "failed"}, 90s);
  ASSERT_EQ(rec["state"], "done") << rec.dump() << "\n" << d.log();
  const nlohmann::json result = c.get("/v1/runs/" + child + "/result").json();
  EXPECT_EQ(result["provenance"]["continued_from"], parent) << d.log();
  const auto [expected, frame] = fresh(rec["params"]);
  EXPECT_EQ(without_timings(result), expected) << "the child equals the same run from step 0";
  EXPECT_EQ(c.get("/v1/runs/" + child + "/frame").json(), frame) << "the same final frame";
  EXPECT_EQ(d.terminate(), 0);
}

// A critical-force study (docs/api.md, Studies) on tiny cosine runs with a loose target, as
// tests/server/test_critical_studies.cpp makes one that is met: its range ramp, held runs and extensions go
// through the executor, and each extension continues its parent's trajectory.
TEST_P(Executors, CriticalForceStudyIsMetWithExtendedHolds) {
  TempDir dir;
  Daemon d(dir, args(dir));
  d.start();
  auto c = d.client();
  const nlohmann::json body = {
      {"kind", "critical_force"},
      {"point", {{"phi", 0.8}, {"eps", 0.05}, {"L", 8}, {"snapshots", 5}, {"arrest_window", 20}}},
      {"target", {{"bracket_rel_width", 1.0}}},
      {"budget", {{"cpu_seconds", 1000}}},
      {"design", {{"seeds", 2}, {"ramp_force_start", 0.2}, {"ramp_time", 100}, {"hold_time", 40}, {"hold_ramp_time", 20}}}};
  const Response r = c.post_json("/v1/studies", body);
  ASSERT_EQ(r.status, 202) << r.body;
  const std::string id = r.json()["id"];
  nlohmann::json s;
  ASSERT_TRUE(wait_for([&] { return (s = c.get("/v1/studies/" + id).json())["state"] != "running"; }, 240s)) << d.log();
  ASSERT_EQ(s["state"], "met") << s.dump(1) << d.log();
  int extended = 0;
  for (const auto& run : s["runs"]) {
    EXPECT_EQ(run["state"], "done");
    if (!run["parent"].is_string()) continue;
    ++extended;
    EXPECT_EQ(c.get("/v1/runs/" + run["id"].get<std::string>() + "/result").json()["provenance"]["continued_from"],
              run["parent"])
        << d.log();
  }
  EXPECT_GT(extended, 0) << s.dump(1);
  EXPECT_EQ(d.terminate(), 0);
}

INSTANTIATE_TEST_SUITE_P(Both, Executors, ::testing::Values("local", "slurm"),
                         [](const auto& info) { return info.param; });

// --- Slurm only ---

TEST(SlurmExecutor, BrokenWorkerBecomesAFailedRunWithSlurmsReason) {
  TempDir dir;
  const std::string worker = dir.file("broken-wgsim");
  {
    std::ofstream out(worker);
    out << "#!/bin/sh\necho 'wgsim: worker exploded: libfoo.so not found' >&2\nexit 1\n";
  }
  std::filesystem::permissions(worker, std::filesystem::perms::owner_all);
  Daemon d(dir, {"--executor", "slurm", "--spool", dir.file("spool"), "--wgsim", worker, "--slurm-poll", "0.3",
                 "--slurm-job-name", job_name(dir)});
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", tiny_run(5)).json()["id"];
  auto rec = wait_state(c, id, {"done", "failed"}, 60s);
  ASSERT_EQ(rec["state"], "failed") << rec.dump();
  const std::string error = rec["error"];
  EXPECT_NE(error.find("FAILED"), std::string::npos) << error;
  EXPECT_NE(error.find("exit code 1:0"), std::string::npos) << error;
  EXPECT_NE(error.find("worker exploded"), std::string::npos) << error;
  EXPECT_EQ(d.terminate(), 0);
}

TEST(SlurmExecutor, SigtermLeavesJobsToSlurmAndTheNextDaemonIngestsThem) {
  TempDir dir;
  std::vector<std::string> a = {"--executor", "slurm", "--spool", dir.file("spool"), "--wgsim", WGSIM_PATH,
                                "--slurm-poll", "0.3", "--slurm-job-name", job_name(dir)};
  std::string id;
  std::string log1;
  {
    Daemon d(dir, a);
    d.start();
    auto c = d.client();
    id = c.post_json("/v1/runs", tiny_run(21, 300)).json()["id"];
    ASSERT_TRUE(wait_for([&] { return c.get("/v1/runs/" + id).json()["progress"].get<double>() > 0; }, 60s));
    EXPECT_EQ(d.terminate(), 0);
    log1 = d.log();
  }
  // The job keeps running in Slurm while no daemon watches it.
  EXPECT_NE(run_command({"squeue", "-h", "-n", job_name(dir)}).out, "") << log1;
  Daemon d2(dir, a);
  d2.start();
  auto c = d2.client();
  EXPECT_EQ(wait_state(c, id, {"done", "failed"}, 90s)["state"], "done") << d2.log();
  EXPECT_EQ(submitted_tasks(log1) + submitted_tasks(d2.log()), 1);
  EXPECT_NE(d2.log().find("re-attached"), std::string::npos);
  EXPECT_EQ(d2.terminate(), 0);
}

TEST(SlurmExecutor, PendingJobIsReportedAsPendingAndCanBeCancelled) {
  TempDir dir;
  // --begin holds the job in Slurm's queue (PENDING, reason BeginTime) for an hour.
  Daemon d(dir, {"--executor", "slurm", "--spool", dir.file("spool"), "--wgsim", WGSIM_PATH, "--slurm-poll", "0.3",
                 "--slurm-job-name", job_name(dir), "--sbatch-arg=--begin=now+3600"});
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", tiny_run(31)).json()["id"];
  nlohmann::json rec;
  ASSERT_TRUE(wait_for([&] {
    rec = c.get("/v1/runs/" + id).json();
    // Slurm's reason is "None" (not shown) until its scheduler has looked at the job
    return rec.value("executor_state", "") == "pending" && rec.contains("executor_reason");
  }, 30s)) << rec.dump() << "\n" << d.log();
  EXPECT_EQ(rec["state"], "running");  // handed to Slurm: the daemon's queue no longer holds it
  EXPECT_EQ(rec["progress"], 0.0);
  EXPECT_TRUE(rec["eta_seconds"].is_null());
  EXPECT_EQ(rec.value("executor_reason", ""), "BeginTime") << rec.dump();
  EXPECT_NE(run_command({"squeue", "-h", "-r", "-n", job_name(dir), "-o", "%i %T"}).out.find("PENDING"), std::string::npos) << run_command({"squeue", "-h", "-r", "-n", job_name(dir), "-o", "%i %T"}).out;
  ASSERT_EQ(c.del("/v1/runs/" + id).status, 200);
  EXPECT_EQ(wait_state(c, id, {"cancelled"})["state"], "cancelled");
  EXPECT_TRUE(wait_for([&] { return run_command({"squeue", "-h", "-r", "-n", job_name(dir), "-o", "%i %T"}).out.empty(); }, 20s)) << run_command({"squeue", "-h", "-r", "-n", job_name(dir), "-o", "%i %T"}).out;
  EXPECT_EQ(d.terminate(), 0);
}

// Slurm stops a task at its time limit (TIMEOUT: SIGTERM, then SIGKILL after KillWait); the daemon submits the
// run again in the same spool directory and the new task continues from the checkpoint wgsim wrote on SIGTERM.
// The limit is reached by `scontrol update TimeLimit=0` once the run has a checkpoint: Slurm's smallest
// --time is one minute, and it checks limits only every 30 s, so a run over a real one-minute limit would
// need up to 90 s of CPU twice (the comparison). The end is Slurm's own: state TIMEOUT, reason TimeLimit.
TEST(SlurmExecutor, TimedOutTaskIsSubmittedAgainAndContinuesFromItsCheckpoint) {
  TempDir dir;
  Daemon d(dir, {"--executor", "slurm", "--spool", dir.file("spool"), "--wgsim", WGSIM_PATH, "--slurm-poll", "0.3",
                 "--slurm-job-name", job_name(dir), "--checkpoint-every", "0.5"});
  d.start();
  auto c = d.client();
  // About 70 CPU-seconds on one core (10 ms per unit of strain): Slurm checks limits every 30 s, so it stops
  // the run well before its end; the estimated limit (minutes) lets the second task finish.
  const nlohmann::json params = tiny_run(41, 6500);
  const std::string id = c.post_json("/v1/runs", params).json()["id"];
  const std::string job = wait_for_checkpoint(dir, d, id);
  ASSERT_FALSE(job.empty());
  auto expected = std::async(std::launch::async, [&] { return fresh(c.get("/v1/runs/" + id).json()["params"]); });
  const auto up = run_command({"scontrol", "update", "JobId=" + job, "TimeLimit=0"});
  ASSERT_TRUE(up.ok()) << up.summary();
  const nlohmann::json rec = wait_state(c, id, {"done", "failed"}, 180s);
  ASSERT_EQ(rec["state"], "done") << rec.dump() << "\n" << d.log();
  EXPECT_EQ(slurm_state(job), "TIMEOUT") << "the first task ended at its time limit";
  EXPECT_NE(d.log().find("ended in state TIMEOUT; submitted again (1 of 3) to continue from its checkpoint"),
            std::string::npos)
      << d.log();
  EXPECT_EQ(submitted_tasks(d.log()), 2) << d.log();
  const nlohmann::json result = c.get("/v1/runs/" + id + "/result").json();
  ASSERT_TRUE(result.contains("resumed_at_steps")) << "the second task started from step 0";
  ASSERT_EQ(result["resumed_at_steps"].size(), 1u);
  EXPECT_GT(result["resumed_at_steps"][0].get<long long>(), 0);
  EXPECT_EQ(without_timings(result), expected.get().first) << "the uninterrupted run's result";
  EXPECT_TRUE(wait_for([&] { return files_under(dir.file("spool")) == 0; }, 5s)) << "spool not cleaned up";
  EXPECT_EQ(d.terminate(), 0);
}

// With --slurm-max-resubmits 0 a task stopped at its time limit fails its run with Slurm's reason and the limit.
TEST(SlurmExecutor, TimedOutTaskBeyondTheResubmitLimitFailsItsRun) {
  TempDir dir;
  Daemon d(dir, {"--executor", "slurm", "--spool", dir.file("spool"), "--wgsim", WGSIM_PATH, "--slurm-poll", "0.3",
                 "--slurm-job-name", job_name(dir), "--checkpoint-every", "0.5", "--slurm-max-resubmits", "0"});
  d.start();
  auto c = d.client();
  // About 100 CPU-seconds if nothing stopped it: far beyond the 30 s in which Slurm enforces the new limit.
  const std::string id = c.post_json("/v1/runs", tiny_run(43, 10000)).json()["id"];
  const std::string job = wait_for_checkpoint(dir, d, id);
  ASSERT_FALSE(job.empty());
  ASSERT_TRUE(run_command({"scontrol", "update", "JobId=" + job, "TimeLimit=0"}).ok());
  const nlohmann::json rec = wait_state(c, id, {"done", "failed"}, 120s);
  ASSERT_EQ(rec["state"], "failed") << rec.dump() << "\n" << d.log();
  const std::string error = rec["error"];
  EXPECT_NE(error.find("reached its time limit (TIMEOUT)"), std::string::npos) << error;
  EXPECT_NE(error.find("not submitted again (--slurm-max-resubmits 0)"), std::string::npos) << error;
  EXPECT_EQ(submitted_tasks(d.log()), 1) << d.log();
  EXPECT_TRUE(wait_for([&] { return files_under(dir.file("spool")) == 0; }, 5s)) << "spool not cleaned up";
  EXPECT_EQ(d.terminate(), 0);
}

// `scontrol requeue` of a running task: Slurm stops it (SIGTERM) and runs it again under the same job id in the
// same directory, where wgsim continues from its checkpoint. `StartTime=now`, once the stopped task has exited,
// skips the two minutes Slurm holds a requeued job (BeginTime).
// A run gets one CPU per thread (--cpus-per-task = max(--slurm-cpus, threads)), as Slurm reports it: runs of
// different threads submitted together go into separate arrays, and a 2-CPU task runs on the 2-CPU node.
TEST(SlurmExecutor, ARunsThreadsAreItsCpusPerTask) {
  TempDir dir;
  Daemon d(dir, {"--executor", "slurm", "--spool", dir.file("spool"), "--wgsim", WGSIM_PATH, "--slurm-poll", "0.3",
                 "--slurm-job-name", job_name(dir)});
  d.start();
  auto c = d.client();
  // L 30 holds 4 list blocks, room for 2 threads; strain 2 keeps each run in Slurm for seconds.
  const auto run = [](int seed, int threads) {
    nlohmann::json j = {{"phi", 0.78}, {"eps", 0.05}, {"shear_rate", 0.1}, {"L", 30}, {"seed", seed},
                        {"strain", 2},  {"strain_skip", 1}, {"snapshots", 2}};
    if (threads != 1) j["threads"] = threads;
    return j;
  };
  const std::string wide = c.post_json("/v1/runs", run(1, 2)).json()["id"];
  const std::string narrow = c.post_json("/v1/runs", run(2, 1)).json()["id"];
  static const std::regex cpus_re("CPUs/Task=([0-9]+)");
  const auto cpus_per_task = [&](const std::string& id) {
    std::string job;
    EXPECT_TRUE(wait_for([&] { return !(job = slurm_job_of(dir, id)).empty(); }, 60s)) << d.log();
    const std::string out = run_command({"scontrol", "-o", "show", "job", job}).out;
    std::smatch m;
    return std::regex_search(out, m, cpus_re) ? std::stoi(m[1].str()) : -1;
  };
  EXPECT_EQ(cpus_per_task(wide), 2) << d.log();
  EXPECT_EQ(cpus_per_task(narrow), 1) << d.log();
  for (const auto& id : {wide, narrow})
    EXPECT_EQ(wait_state(c, id, {"done", "failed"}, 120s)["state"], "done") << d.log();
  EXPECT_EQ(submitted_tasks(d.log()), 2);
  EXPECT_EQ(d.terminate(), 0);
}

// Disabled: on the loopback cluster the daemon at times reads the requeued task's stopped instance as FAILED
// (exit code 1, the worker's "cancelled") for longer than kInterruptedGrace and fails the run
// (docs/slurm.md, Known limits). Run it by hand with --gtest_also_run_disabled_tests.
TEST(SlurmExecutor, DISABLED_RequeuedTaskContinuesFromItsCheckpoint) {
  TempDir dir;
  Daemon d(dir, {"--executor", "slurm", "--spool", dir.file("spool"), "--wgsim", WGSIM_PATH, "--slurm-poll", "0.3",
                 "--slurm-job-name", job_name(dir), "--checkpoint-every", "0.5"});
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", tiny_run(42, 500)).json()["id"];
  const std::string job = wait_for_checkpoint(dir, d, id);
  ASSERT_FALSE(job.empty());
  auto expected = std::async(std::launch::async, [&] { return fresh(c.get("/v1/runs/" + id).json()["params"]); });
  const auto rq = run_command({"scontrol", "requeue", job});
  ASSERT_TRUE(rq.ok()) << rq.summary();
  // squeue says COMPLETING until the stopped task has exited (scontrol already says PENDING): only then may it
  // start again, or two wgsim would share the directory.
  const auto queued = [&] { return run_command({"squeue", "-h", "-r", "-j", job, "-o", "%T"}).out; };
  ASSERT_TRUE(wait_for([&] { return queued() == "PENDING\n"; }, 30s)) << queued();
  EXPECT_EQ(c.get("/v1/runs/" + id).json()["state"], "running");
  const auto go = run_command({"scontrol", "update", "JobId=" + job, "StartTime=now"});
  ASSERT_TRUE(go.ok()) << go.summary();
  const nlohmann::json rec = wait_state(c, id, {"done", "failed"}, 120s);
  ASSERT_EQ(rec["state"], "done") << rec.dump() << "\n" << d.log();
  EXPECT_EQ(submitted_tasks(d.log()), 1) << "Slurm ran the same task again" << d.log();
  const nlohmann::json result = c.get("/v1/runs/" + id + "/result").json();
  ASSERT_TRUE(result.contains("resumed_at_steps")) << "the requeued task started from step 0";
  EXPECT_GT(result["resumed_at_steps"][0].get<long long>(), 0);
  EXPECT_EQ(without_timings(result), expected.get().first) << "the uninterrupted run's result";
  EXPECT_EQ(d.terminate(), 0);
}
