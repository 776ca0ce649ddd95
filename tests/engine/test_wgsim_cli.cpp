// wgsim as a user runs it: parameters, exit codes, messages and files.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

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
}

TEST(WgsimCli, BadParameterExitsTwoNamesFieldAndWritesNothing) {
  const fs::path out = temp_dir() / "bad.json";
  fs::remove(out);
  auto o = run("--phi 1.5 --out " + out.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.output.find("phi"), std::string::npos) << o.output;
  EXPECT_NE(o.output.find("[0.05, 0.9]"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(out));
  o = run("--integrator rk4 --out " + out.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.output.find("integrator"), std::string::npos) << o.output;
  o = run("--dt fast --out " + out.string());
  EXPECT_EQ(o.code, 2);
  EXPECT_NE(o.output.find("dt"), std::string::npos) << o.output;
  o = run("--phi abc");
  EXPECT_EQ(o.code, 2);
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
