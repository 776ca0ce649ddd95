// wgsim as a user runs it: parameters, exit codes, messages and files.
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "wetgran/run/run_cost.h"
#include "wetgran/sanitizers.h"

namespace fs = std::filesystem;

namespace {

struct Outcome {
  int code;
  std::string output;  // stdout + stderr
};

Outcome run(const std::string& args) {
  const std::string cmd = std::string(WGSIM_PATH) + " " + args + " 2>&1";
  FILE* f = popen(cmd.c_str(), "r");
  std::string out;
  char buf[4096];
  while (std::size_t n = fread(buf, 1, sizeof buf, f)) out.append(buf, n);
  const int status = pclose(f);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

fs::path temp_dir() {
  fs::path d = fs::temp_directory_path() / ("wgsim_cli_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

const char* kTiny = "--phi 0.75 --eps 0.05 --shear-rate 0.1 --L 8 --seed 3 --strain 1 --strain-skip 0.5 --snapshots 5";

}  // namespace

TEST(WgsimCli, RunWritesResultWithSpecFields) {
  const fs::path out = temp_dir() / "r.json";
  const auto o = run(std::string(kTiny) + " --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("sigma_xy"), std::string::npos) << "prints the stress";
  for (const char* unit : {" tau ", " s\n", "F_c/D", "ruptures per disk per unit strain"})
    EXPECT_NE(o.output.find(unit), std::string::npos) << "the summary gives units: " << unit << "\n" << o.output;
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  for (const char* k : {"status", "params", "N", "phi_actual", "n_a", "dt", "steps", "cpu_seconds", "wall_seconds",
                        "snapshots", "summary"})
    EXPECT_TRUE(j.contains(k)) << k;
  EXPECT_EQ(j["status"], "ok");
  EXPECT_EQ(j["params"]["seed"], 3);
  EXPECT_EQ(j["params"]["integrator"], "gear5");
  EXPECT_EQ(j["snapshots"].size(), 5u);
  for (const char* k : {"stress_mean", "nu_measured", "ruptures", "energy_balance_residual"})
    EXPECT_TRUE(j["summary"].contains(k)) << k;
  // The provenance: engine version, build, host, start and end.
  const auto& p = j.at("provenance");
  EXPECT_EQ(p["engine_version"], j["engine_version"]);
  for (const char* k : {"commit", "compiler", "type"}) EXPECT_FALSE(p["build"][k].get<std::string>().empty()) << k;
  EXPECT_FALSE(p["host"].get<std::string>().empty());
  const std::string start = p["started_at"], end = p["finished_at"];
  EXPECT_EQ(start.size(), 20u) << start;  // 2026-12-16T17:40:05Z
  EXPECT_EQ(start.back(), 'Z');
  EXPECT_LE(start, end);
  // The force sweep's kernel: a vector one where the CPU has one (Hertz law), scalar for other exponents.
  const std::string kernel = p.at("pair_kernel");
  EXPECT_TRUE(kernel == "scalar" || kernel == "avx2" || kernel == "avx512") << kernel;
  if (__builtin_cpu_supports("avx2")) {
    EXPECT_NE(kernel, "scalar");
  }
  const fs::path general = temp_dir() / "alpha2.json";
  ASSERT_EQ(run(std::string(kTiny) + " --alpha 2 --out " + general.string()).code, 0);
  std::ifstream in2(general);
  EXPECT_EQ(nlohmann::json::parse(in2)["provenance"]["pair_kernel"], "scalar");
}

// A stress run as a user runs it: the parameters from the table's flags, the result with the shear rate and
// strain of every snapshot and the start-up and arrest in the summary; a bad value exits 2 naming the flag's field.
TEST(WgsimCli, StressRunWritesTheShearRateAndItsEvents) {
  const fs::path out = temp_dir() / "stress.json";
  const auto o = run("--protocol stress --phi 0.78 --eps 0.05 --L 10 --stress 0.3 --time 20 --time-skip 5 "
                     "--snapshots 4 --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("shear rate mean"), std::string::npos) << o.output;
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["params"]["protocol"], "stress");
  EXPECT_EQ(j["params"]["stress"], 0.3);
  EXPECT_FALSE(j["params"].contains("shear_rate"));
  ASSERT_EQ(j["snapshots"].size(), 4u);
  double strain = 0;
  for (const auto& s : j["snapshots"]) {
    EXPECT_GT(s.at("strain").get<double>(), strain) << "the strain accumulates while the packing flows";
    strain = s["strain"];
    EXPECT_GT(s.at("shear_rate").get<double>(), 0.0);
    EXPECT_EQ(s.at("stress_target"), 0.3);
  }
  EXPECT_EQ(j["summary"]["startup"]["started"], true);
  EXPECT_EQ(j["summary"]["arrest"]["arrested"], false);
  EXPECT_EQ(j["summary"]["strain"], strain);
  const auto bad = run("--protocol stress --phi 0.78 --eps 0.05 --L 10 --stress -1 --out " +
                       (temp_dir() / "bad.json").string());
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("stress"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("[0, 100]"), std::string::npos) << bad.output;
}

// --preset (parameters/protocol_presets.h): the result's params hold the preset's values at the run's L; a value
// the preset sets may not be given too; an unknown name is refused naming the option; an error in a value the
// preset set names the preset.
TEST(WgsimCli, PresetWritesItsValuesAtTheRunsL) {
  const fs::path out = temp_dir() / "preset.json";
  fs::remove(out);
  const std::string point = "--phi 0.7 --eps 0.05 --shear-rate 0.1 --L 8 --seed 3 -q --no-frame --no-profiles ";
  auto o = run(point + "--preset strain-10L --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  std::ifstream in(out);
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["params"]["strain"], 80.0);
  EXPECT_EQ(j["params"]["strain_skip"], 32.0);
  EXPECT_EQ(j["params"]["snapshots"], 150);
  EXPECT_FALSE(j["params"].contains("preset"));
  EXPECT_EQ(j["snapshots"].size(), 150u);
  o = run(point + "--preset paper --strain-skip 1");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("strain_skip: preset 'paper' sets strain_skip"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("option --strain-skip"), std::string::npos) << o.output;
  o = run(point + "--preset strain10");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("preset: unknown preset \"strain10\""), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("option --preset"), std::string::npos) << o.output;
  // A limit hit by a value the preset set says so, not that the value is the default.
  o = run("--phi 0.7 --eps 0.05 --shear-rate 1e-5 --L 2000 --preset strain-10L -q");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("option --strain (not given: set by preset 'strain-10L'"), std::string::npos) << o.output;
}

TEST(WgsimCli, ARangeErrorOfADefaultSaysItIsTheDefault) {
  // --strain 1 with the default strain_skip (4): the error names the option and says the 4 was not given.
  auto o = run("--phi 0.7 --eps 0.05 --shear-rate 0.1 --L 8 --strain 1 --snapshots 3 -q --no-frame");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("strain_skip: value 4 is out of range"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("option --strain-skip (not given: the value is its default"), std::string::npos) << o.output;
  // A value the user gave is not called a default.
  o = run("--phi 0.7 --eps 0.05 --shear-rate 0.1 --L 8 --strain 1 --strain-skip 2 --snapshots 3 -q --no-frame");
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_EQ(o.output.find("default"), std::string::npos) << o.output;
}

TEST(WgsimCli, BadParameterExitsTwoNamesFieldAndWritesNothing) {
  const fs::path out = temp_dir() / "bad.json";
  fs::remove(out);
  auto o = run("--phi 1.5 --out " + out.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.output.find("phi"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("[0.05, 0.9]"), std::string::npos) << o.output;
  // The value was given: the error must not say it was not.
  EXPECT_EQ(o.output.find("not given"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(out));
  const std::string point = "--phi 0.78 --eps 0.05 --shear-rate 0.02 ";
  o = run(point + "--integrator rk4 --out " + out.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.output.find("integrator"), std::string::npos) << o.output;
  o = run(point + "--dt fast --out " + out.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.output.find("dt"), std::string::npos) << o.output;
  // The state point has no default: a missing one names its option.
  o = run("--phi 0.78 --eps 0.05 --out " + out.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.output.find("shear_rate: is required"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("option --shear-rate"), std::string::npos) << o.output;
  o = run("--phi abc");
  EXPECT_EQ(o.code, 2);
  // The seed is compared as an integer: 2^53 + 1 is refused (as a double it would be 2^53, the largest seed).
  o = run(point + "--seed 9007199254740993 --out " + out.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.output.find("seed: value 9007199254740993 is out of range (allowed: integer [0, 2^53])"),
            std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("option --seed"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST(WgsimCli, JobFileIsTheWorkerEntryPoint) {
  const fs::path dir = temp_dir();
  {
    std::ofstream job(dir / "job.json");
    job << R"({"phi":0.75,"eps":0.05,"shear_rate":0.1,"L":8,"seed":3,"strain":1,"strain_skip":0.5,"snapshots":5})";
  }
  const auto a = run("--job " + (dir / "job.json").string() + " --out " + (dir / "a.json").string() + " -q");
  ASSERT_EQ(a.code, 0) << a.output;
  const auto b = run(std::string(kTiny) + " --out " + (dir / "b.json").string() + " -q");
  ASSERT_EQ(b.code, 0) << b.output;
  auto ja = nlohmann::json::parse(std::ifstream(dir / "a.json"));
  auto jb = nlohmann::json::parse(std::ifstream(dir / "b.json"));
  EXPECT_EQ(ja["snapshots"].dump(), jb["snapshots"].dump()) << "same parameters, same result";
}

TEST(WgsimCli, UnstableRunExitsOneWithReason) {
  const fs::path out = temp_dir() / "unstable.json";
  const auto o = run(std::string(kTiny) + " --dt 0.08 --out " + out.string() + " -q");
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.output.find("step"), std::string::npos) << o.output;
  const auto j = nlohmann::json::parse(std::ifstream(out));
  EXPECT_EQ(j["status"], "failed");
  EXPECT_NE(j["error"].get<std::string>().find("step"), std::string::npos);
}

// A run stopped by the energy guard says that its tolerance was reached (with the error and dt), not a guess
// at the cause: the tolerance may be what is too tight.
TEST(WgsimCli, EnergyGuardNamesTheToleranceReached) {
  const fs::path out = temp_dir() / "energy_tol.json";
  const auto o = run(std::string(kTiny) + " --energy-tol 1e-12 --out " + out.string() + " -q");
  EXPECT_EQ(o.code, 1) << o.output;
  const auto j = nlohmann::json::parse(std::ifstream(out));
  EXPECT_EQ(j["status"], "failed");
  const std::string error = j["error"];
  EXPECT_NE(error.find("energy_tol reached: the energy-ledger error "), std::string::npos) << error;
  EXPECT_NE(error.find("exceeds energy_tol 1e-12"), std::string::npos) << error;
  EXPECT_EQ(error.find("likely"), std::string::npos) << error;
}

TEST(WgsimCli, SpecsBeyondTheEngineAreRefusedNamingTheField) {
  // Each of these is beyond what the engine can compute: a runaway time step, or a step count beyond the limit.
  const fs::path out = temp_dir() / "refused.json";
  const std::string base =
      "--phi 0.7 --eps 0.05 --shear-rate 0.1 --L 8 --strain 1 --strain-skip 0.5 --snapshots 3 -q --out " + out.string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"--dt 0.9", "dt"},
      {"--dt 1", "dt"},
      {"--C 1e-223", "C"},
      {"--dt 0.9 --integrator verlet", "dt"},
      {"--dt 0.9 --eps 0", "dt"},
      {"--shear-rate 1e-300", "shear_rate"},
      {"--dt 1e-300", "dt"},
      {"--dt-factor 1e-300", "dt_factor"},
  };
  for (const auto& [extra, field] : cases) {
    fs::remove(out);
    const auto o = run(base + " " + extra);
    EXPECT_EQ(o.code, 2) << extra << ": " << o.output;
    EXPECT_NE(o.output.find("wgsim: " + field + ": "), std::string::npos) << extra << ": " << o.output;
    EXPECT_NE(o.output.find("(allowed: "), std::string::npos) << extra << ": " << o.output;
    EXPECT_FALSE(fs::exists(out)) << extra;
  }
}

TEST(WgsimCli, RunawayDiskEndsFailedNotInACrash) {
  // Accepted (about one step per collision) but unstable with the guards relaxed: a disk jumps by more
  // than the box in one step. The run must end "failed" naming it, never index a cell with it.
  const fs::path out = temp_dir() / "runaway.json";
  const auto o = run("--phi 0.9 --eps 0 --shear-rate 0.1 --L 8 --strain 1 --strain-skip 0.5 --snapshots 3 --dt 0.12 "
                     "--velocity-noise 0 --max-overlap 1 --energy-tol 1e6 --seed 1 -q --out " + out.string());
  EXPECT_EQ(o.code, 1) << o.output;
  const auto j = nlohmann::json::parse(std::ifstream(out));
  EXPECT_EQ(j["status"], "failed");
  const std::string error = j["error"];
  EXPECT_NE(error.find("step "), std::string::npos) << error;
  EXPECT_NE(error.find("outside the box"), std::string::npos) << error;
}

TEST(WgsimCli, SigtermEndsTheRunCancelledWithExitThree) {
  // A run far too long to end by itself; it is stopped once its progress file says it is under way.
  const fs::path dir = temp_dir();
  const fs::path out = dir / "cancelled.json", progress = dir / "cancelled-progress.json";
  fs::remove(out);
  fs::remove(progress);
  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    ::execl(WGSIM_PATH, WGSIM_PATH, "--phi", "0.75", "--eps", "0.05", "--shear-rate", "0.1", "--L", "8", "--strain",
            "1000", "--no-frame", "-q", "--out", out.c_str(), "--progress-file", progress.c_str(),
            static_cast<char*>(nullptr));
    ::_exit(127);
  }
  // Not a timing assertion: the wait only bounds a broken wgsim (one poll every 10 ms, 2 minutes at most).
  for (int i = 0; i < 12000 && !fs::exists(progress); ++i) ::usleep(10000);
  const bool started = fs::exists(progress);
  ::kill(pid, started ? SIGTERM : SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(started) << "no progress file from wgsim";
  ASSERT_TRUE(WIFEXITED(status)) << "ended by a signal";
  EXPECT_EQ(WEXITSTATUS(status), 3);
  const auto j = nlohmann::json::parse(std::ifstream(out));
  EXPECT_EQ(j["status"], "cancelled");
}

TEST(WgsimCli, NegativeZeroIsEchoedAsZero) {
  const fs::path out = temp_dir() / "zero.json";
  const auto o = run(std::string(kTiny) + " --velocity-noise -0.0 -q --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  const auto j = nlohmann::json::parse(std::ifstream(out));
  EXPECT_EQ(j["params"]["velocity_noise"].dump(), "0.0");
}

namespace {
// Peak resident bytes of one wgsim run, from the kernel's accounting of the child.
double max_rss_bytes(const std::string& args) {
  const std::string cmd = "exec " + std::string(WGSIM_PATH) + " " + args + " >/dev/null 2>&1";
  const pid_t pid = fork();
  if (pid == 0) {
    execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  rusage ru{};
  wait4(pid, &status, 0, &ru);
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
  return 1024.0 * static_cast<double>(ru.ru_maxrss);  // Linux: kilobytes
}
}  // namespace

TEST(WgsimCli, CostModelMemoryMatchesTheMeasuredPeak) {
  if (wetgran::kAddressSanitizer) GTEST_SKIP() << "sanitizer build: ASan inflates resident memory";
  // A mid-size run: ~9,700 disks, 200 snapshots with profiles, the frame kept.
  const std::string params = "--phi 0.78 --eps 0.05 --shear-rate 0.02 --L 100 --strain 0.002 --strain-skip 0 --snapshots 200";
  wetgran::RunSpec s;
  s.L = 100;
  s.strain = 0.002;
  s.strain_skip = 0;
  s.snapshots = 200;
  const double estimate = wetgran::estimate_cost(s).memory_bytes;
  const double measured = max_rss_bytes(params + " -q --out " + (temp_dir() / "mem.json").string());
  EXPECT_LT(estimate, 1.5 * measured) << "estimate " << estimate << " measured " << measured;
  EXPECT_GT(estimate, measured / 1.5) << "estimate " << estimate << " measured " << measured;
}

TEST(WgsimCli, CostModelResultSizeMatchesTheResultFile) {
  // 400 snapshots with profiles and windows at L = 8 and a frame at L = 40: both parts of the estimate.
  const fs::path out = temp_dir() / "size.json";
  auto o = run("--phi 0.8 --eps 0.05 --shear-rate 0.05 --L 40 --strain 0.02 --strain-skip 0 --snapshots 400 -q --out " +
               out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  wetgran::RunSpec s;
  s.phi = 0.8;
  s.L = 40;
  s.shear_rate = 0.05;
  s.strain = 0.02;
  s.strain_skip = 0;
  s.snapshots = 400;
  const double estimate = wetgran::estimate_cost(s).result_bytes;
  const double measured = static_cast<double>(fs::file_size(out));
  EXPECT_LT(estimate, 1.2 * measured) << "estimate " << estimate << " measured " << measured;
  EXPECT_GT(estimate, measured / 1.2) << "estimate " << estimate << " measured " << measured;
}

TEST(WgsimCli, UnknownNamesAreReportedWithTheNearestOne) {
  auto o = run(std::string(kTiny) + " --shear-rat 0.1");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.output.find("wgsim: unknown option --shear-rat; did you mean --shear-rate?"), std::string::npos)
      << o.output;
  o = run("fti r.json");
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.output.find("unknown command fti; did you mean fit?"), std::string::npos) << o.output;
  o = run("--help");
  EXPECT_EQ(o.code, 0);
  EXPECT_EQ(o.output.find("strain_skip"), std::string::npos) << "help names wgsim's flags: " << o.output;
}

namespace {
std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
}  // namespace

// The docs' parameter tables are `wgsim parameters` output: a default, range or unit changed in the table
// and not in the docs fails here (regenerate the section with the command).
TEST(WgsimCli, DocsParameterTablesAreTheTables) {
  const fs::path docs = fs::path(WETGRAN_SOURCE_DIR) / "docs";
  for (const auto& [table, doc] :
       {std::pair{"run", "result-format.md"}, {"presets", "result-format.md"}, {"analysis", "analysis.md"}}) {
    const auto o = run(std::string("parameters --table ") + table);
    ASSERT_EQ(o.code, 0) << o.output;
    ASSERT_GT(o.output.size(), 200u) << o.output;
    EXPECT_NE(read_text(docs / doc).find(o.output), std::string::npos)
        << "docs/" << doc << " does not hold `wgsim parameters --table " << table << "`:\n" << o.output;
  }
}

// Checkpoints (docs/engine.md, Checkpoints): a real wgsim process killed with SIGKILL or stopped with SIGTERM,
// then resumed from its checkpoint file, writes the result of the uninterrupted run.
namespace {
// About a second of CPU time: long enough to be killed after its first checkpoint (0.05 s CPU) and before its
// end.
const char* kLong = "--phi 0.78 --eps 0.05 --shear-rate 0.1 --L 30 --seed 4 --strain 3 --strain-skip 1.5 --snapshots 5";

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

pid_t spawn_wgsim(const std::string& args) {
  const std::vector<std::string> words = split(args);
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(WGSIM_PATH)};
    for (const auto& w : words) argv.push_back(const_cast<char*>(w.c_str()));
    argv.push_back(nullptr);
    ::freopen("/dev/null", "w", stderr);
    ::execv(WGSIM_PATH, argv.data());
    ::_exit(127);
  }
  return pid;
}

// Not a timing assertion: the wait only bounds a broken wgsim (one poll every 10 ms, 2 minutes at most).
bool wait_for_file(const fs::path& p) {
  for (int i = 0; i < 12000 && !fs::exists(p); ++i) ::usleep(10000);
  return fs::exists(p);
}

// A result file without the timings and the resume record: what must equal the uninterrupted run's.
nlohmann::json physics_of(const fs::path& p) {
  nlohmann::json j = nlohmann::json::parse(std::ifstream(p));
  for (const char* k : {"cpu_seconds", "wall_seconds", "resumed_at_steps", "provenance", "checkpoint_note"}) j.erase(k);
  return j;
}

const nlohmann::json& uninterrupted_long_run() {
  static const nlohmann::json j = [] {
    const fs::path out = temp_dir() / "long-uninterrupted.json";
    const auto o = run(std::string(kLong) + " -q --out " + out.string());
    EXPECT_EQ(o.code, 0) << o.output;
    return physics_of(out);
  }();
  return j;
}
}  // namespace

TEST(WgsimCli, KilledRunResumesFromItsCheckpointToTheSameResult) {
  const nlohmann::json& expected = uninterrupted_long_run();
  const fs::path dir = temp_dir();
  const fs::path ckpt = dir / "killed.ckpt", out = dir / "killed.json";
  fs::remove(ckpt);
  fs::remove(out);
  const std::string checkpointing = " --checkpoint " + ckpt.string() + " --checkpoint-every 0.05";
  const pid_t pid = spawn_wgsim(std::string(kLong) + checkpointing + " -q --out " + out.string());
  ASSERT_GT(pid, 0);
  const bool written = wait_for_file(ckpt);
  ::kill(pid, SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(written) << "no checkpoint from wgsim";
  ASSERT_TRUE(WIFSIGNALED(status)) << "wgsim ended before it was killed";
  ASSERT_FALSE(fs::exists(out));

  // A damaged copy is refused, and that run starts from step 0 and gets there too.
  const fs::path damaged = dir / "damaged.ckpt", from_zero = dir / "from-zero.json";
  const std::string bytes = read_text(ckpt);
  std::ofstream(damaged, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  auto o = run(std::string(kLong) + " -q --resume " + damaged.string() + " --out " + from_zero.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("checkpoint refused: checksum mismatch"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("the run starts from step 0"), std::string::npos) << o.output;
  EXPECT_EQ(physics_of(from_zero), expected);
  EXPECT_FALSE(nlohmann::json::parse(std::ifstream(from_zero)).contains("resumed_at_steps"));

  // As a requeued worker runs it: the same command, resuming from the file it checkpoints to.
  o = run(std::string(kLong) + checkpointing + " --resume " + ckpt.string() + " --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("continued from the checkpoint at step"), std::string::npos) << o.output;
  const auto result = nlohmann::json::parse(std::ifstream(out));
  ASSERT_TRUE(result.contains("resumed_at_steps")) << "the result says it was resumed";
  ASSERT_EQ(result["resumed_at_steps"].size(), 1u);
  EXPECT_GT(result["resumed_at_steps"][0].get<std::int64_t>(), 0);
  EXPECT_LT(result["resumed_at_steps"][0].get<std::int64_t>(), result["steps"].get<std::int64_t>());
  EXPECT_EQ(physics_of(out), expected);
  EXPECT_FALSE(fs::exists(ckpt)) << "the checkpoint of a finished run is removed";
}

TEST(WgsimCli, SigtermWritesACheckpointThatResumes) {
  const nlohmann::json& expected = uninterrupted_long_run();
  const fs::path dir = temp_dir();
  const fs::path ckpt = dir / "stopped.ckpt", out = dir / "stopped.json", progress = dir / "stopped-progress.json";
  for (const auto& p : {ckpt, out, progress}) fs::remove(p);
  // No checkpoint by CPU time in this run: the one there is comes from the stop.
  const std::string checkpointing = " --checkpoint " + ckpt.string() + " --checkpoint-every 1e6";
  const pid_t pid = spawn_wgsim(std::string(kLong) + checkpointing + " -q --out " + out.string() +
                                " --progress-file " + progress.string());
  ASSERT_GT(pid, 0);
  const bool started = wait_for_file(progress);
  ::kill(pid, started ? SIGTERM : SIGKILL);
  int status = 0;
  ::waitpid(pid, &status, 0);
  ASSERT_TRUE(started) << "no progress file from wgsim";
  ASSERT_TRUE(WIFEXITED(status)) << "ended by a signal";
  ASSERT_EQ(WEXITSTATUS(status), 3) << "cancelled";
  ASSERT_TRUE(fs::exists(ckpt)) << "a stopped run keeps its checkpoint";
  const auto o = run(std::string(kLong) + " -q --resume " + ckpt.string() + " --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_EQ(nlohmann::json::parse(std::ifstream(out))["resumed_at_steps"].size(), 1u) << "resumed, not rerun";
  EXPECT_EQ(physics_of(out), expected);
}

TEST(WgsimCli, MissingCheckpointStartsFromZeroAndCheckpointFlagsAreChecked) {
  const fs::path dir = temp_dir();
  const fs::path out = dir / "missing.json", plain = dir / "missing-plain.json";
  auto o = run(std::string(kTiny) + " -q --out " + plain.string());
  ASSERT_EQ(o.code, 0) << o.output;
  o = run(std::string(kTiny) + " -q --resume " + (dir / "nowhere.ckpt").string() + " --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_NE(o.output.find("no checkpoint at"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("starts from step 0"), std::string::npos) << o.output;
  EXPECT_EQ(physics_of(out), physics_of(plain));

  o = run(std::string(kTiny) + " --checkpoint-every 10 --out " + out.string());
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("--checkpoint"), std::string::npos) << o.output;
  o = run(std::string(kTiny) + " --checkpoint " + (dir / "c.ckpt").string() + " --checkpoint-every 0 --out " +
          out.string());
  EXPECT_EQ(o.code, 2) << o.output;
  EXPECT_NE(o.output.find("--checkpoint-every"), std::string::npos) << o.output;
  o = run("--help");
  for (const char* flag : {"--checkpoint ", "--checkpoint-every", "--resume", "starts from step 0"})
    EXPECT_NE(o.output.find(flag), std::string::npos) << flag << " in --help";
}

// Whatever is where the checkpoint should be but cannot be one starts the run from step 0, with the reason in the
// result's checkpoint_note; nothing of it is read into memory. A run with no checkpoint at all has no note.
TEST(WgsimCli, UnusableCheckpointStartsFromZeroWithANote) {
  const fs::path dir = temp_dir() / "unusable";
  fs::create_directories(dir);
  const fs::path plain = dir / "plain.json", out = dir / "out.json";
  auto o = run(std::string(kTiny) + " -q --out " + plain.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_FALSE(nlohmann::json::parse(std::ifstream(plain)).contains("checkpoint_note")) << "no note without one";
  o = run(std::string(kTiny) + " -q --resume " + (dir / "nowhere.ckpt").string() + " --out " + out.string());
  ASSERT_EQ(o.code, 0) << o.output;
  EXPECT_FALSE(nlohmann::json::parse(std::ifstream(out)).contains("checkpoint_note")) << "a first start: no note";

  const fs::path a_directory = dir / "checkpoint.bin";
  fs::create_directories(a_directory);
  // Larger than any checkpoint of this run (a sparse file: it takes no space).
  const fs::path huge = dir / "huge.ckpt";
  std::ofstream(huge).close();
  fs::resize_file(huge, 64ull << 30);
  // The magic of a checkpoint and then bytes that are none.
  const fs::path truncated = dir / "truncated.ckpt";
  std::ofstream(truncated, std::ios::binary) << std::string("WGCKPT\r\n", 8) << std::string(100, 'x');
  const std::vector<std::pair<fs::path, std::string>> cases = {
      {a_directory, "it is a directory"},
      {"/dev/zero", "not a regular file"},
      {huge, "more than a checkpoint of this run can be"},
      {truncated, "checkpoint refused"},
  };
  const nlohmann::json expected = physics_of(plain);
  for (const auto& [path, reason] : cases) {
    fs::remove(out);
    o = run(std::string(kTiny) + " -q --resume " + path.string() + " --out " + out.string());
    ASSERT_EQ(o.code, 0) << path << ": " << o.output;
    EXPECT_EQ(o.output.find("bad_alloc"), std::string::npos) << o.output;
    const auto result = nlohmann::json::parse(std::ifstream(out));
    ASSERT_TRUE(result.contains("checkpoint_note")) << path;
    const std::string note = result["checkpoint_note"];
    EXPECT_EQ(note.rfind("checkpoint not used: ", 0), 0u) << note;
    EXPECT_NE(note.find(reason), std::string::npos) << note;
    EXPECT_NE(note.find("the run started from step 0"), std::string::npos) << note;
    EXPECT_EQ(note.find(dir.string()), std::string::npos) << "the note names no path: " << note;
    EXPECT_FALSE(result.contains("resumed_at_steps")) << path;
    EXPECT_EQ(physics_of(out), expected) << path;
  }
}
