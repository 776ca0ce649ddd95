// `wgsim fit --critical` and `wgsim fit --universality` as a user runs them: the real wgsim binary as a
// child process on result files written here; stdout is one JSON document, messages go to stderr.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <initializer_list>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "synthetic.h"
#include "synthetic_cosine.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

struct Outcome {
  int code;
  std::string out, err;
};

// Strings joined piece by piece: GCC 12 warns (-Wrestrict) on chains of + with std::to_string.
std::string cat(std::initializer_list<std::string> parts) {
  std::string s;
  for (const auto& p : parts) s += p;
  return s;
}

class WgsimCritical : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("wgsim_critical_" + std::to_string(::getpid()) + "_" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Outcome run(const std::string& args) {
    const fs::path err = dir_ / "stderr.txt";
    const std::string cmd = std::string(WGSIM_PATH) + " fit " + args + " 2>" + err.string();
    FILE* f = popen(cmd.c_str(), "r");
    std::string out;
    char buf[4096];
    while (std::size_t n = fread(buf, 1, sizeof buf, f)) out.append(buf, n);
    const int status = pclose(f);
    std::ifstream in(err);
    std::stringstream e;
    e << in.rdbuf();
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out, e.str()};
  }

  std::string write(const std::string& name, const json& j) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path) << j.dump();
    return path;
  }

  // Two decreasing-ramp runs at (phi, 0.05, 18) arresting at F - 0.01 and F + 0.01; per seed two runs held
  // after a flowing start, at F - 0.02 (arrests) and F + 0.02 (flows to the end); one fixed-force run.
  std::string cosine_point(double phi, double F) {
    std::string files;
    for (std::uint64_t seed = 1; seed <= 2; ++seed) {
      synth::CosineRun r = synth::ramp_run(seed, 0.6, 0.05, 4000, F + (seed == 1 ? -0.01 : 0.01));
      r.phi = phi;
      files += cat({" ", write(cat({"cos-", std::to_string(phi), "-", std::to_string(seed), ".json"}),
                               synth::cosine_result(r))});
      for (const bool arrests : {true, false}) {
        const double force = F + (arrests ? -0.02 : 0.02);
        synth::CosineRun h = synth::ramp_run(seed, 0.6, force, 100, force);
        h.phi = phi;
        h.time = 2000;
        h.arrested = arrests;
        h.arrest_time = 900;
        files += cat({" ", write(cat({"held-", std::to_string(phi), "-", std::to_string(seed), arrests ? "a" : "f",
                                      ".json"}),
                                 synth::cosine_result(h))});
      }
    }
    synth::CosineRun fixed;
    fixed.phi = phi;
    fixed.force_amplitude = 0.5;
    files += cat({" ", write(cat({"fixed-", std::to_string(phi), ".json"}), synth::cosine_result(fixed))});
    return files;
  }

  // Shear runs at (phi, 0.05, 20 -> 18): three rates, three seeds, uniform profiles, nu_measured varying
  // by seed so that its fit has errors.
  std::string shear_point(double phi) {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> g(0.0, 0.003);
    const synth::FlowLaw law;
    std::string files;
    for (double gd : {0.02, 0.05, 0.1})
      for (std::uint64_t seed = 1; seed <= 3; ++seed) {
        synth::RunParams p;
        p.phi = phi;
        p.L = 18;
        p.shear_rate = gd;
        p.seed = seed;
        p.nu_measured = 1.6 + 20 * gd * gd + 0.02 * static_cast<double>(seed);
        std::vector<json> snaps;
        for (int k = 0; k < 3; ++k) {
          synth::Sigma s = law.at(gd);
          s.xy += g(rng);
          s.xx += g(rng), s.yx += g(rng), s.yy += g(rng);
          snaps.push_back(synth::snapshot(4 + k, synth::ideal_profile(gd, p.L), s));
        }
        files += cat({" ", write(cat({"shear-", std::to_string(gd), "-", std::to_string(seed), ".json"}),
                                 synth::result(p, snaps))});
      }
    return files;
  }

  fs::path dir_;
};

}  // namespace

TEST_F(WgsimCritical, CriticalPrintsOneDocumentPerPointWithTheShearNu) {
  const std::string cosine = cosine_point(0.78, 0.3) + cosine_point(0.74, 0.2), shear = shear_point(0.78);
  const Outcome shear_fit = run(shear);
  ASSERT_EQ(shear_fit.code, 0) << shear_fit.err;
  const json fit = json::parse(shear_fit.out);
  ASSERT_TRUE(fit["theory"]["nu_measured"].is_number()) << fit["theory"].dump();

  const Outcome o = run("--critical" + cosine + shear);
  ASSERT_EQ(o.code, 0) << o.err;
  const json doc = json::parse(o.out);
  ASSERT_EQ(doc["points"].size(), 2u) << o.out;
  const json& p74 = doc["points"][0];
  const json& p78 = doc["points"][1];
  EXPECT_EQ(p74["kind"], "critical_force");
  EXPECT_DOUBLE_EQ(p74["phi"].get<double>(), 0.74);
  // The sustained reading: the held runs bracket [0.18, 0.22] for both seeds, so the error is the
  // half-width; the ramps' 0.2 +- 0.01 is the quick estimate beside it.
  EXPECT_EQ(p74["reading"], "sustained");
  EXPECT_NEAR(p74["F_c"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(p74["F_c_err"].get<double>(), 0.02, 1e-12);
  EXPECT_NEAR(p74["sustained"]["F_low"].get<double>(), 0.18, 1e-12);
  EXPECT_NEAR(p74["sustained"]["F_high"].get<double>(), 0.22, 1e-12);
  EXPECT_NEAR(p74["F_c_ramp"].get<double>(), 0.2, 1e-12);
  EXPECT_NEAR(p74["F_c_ramp_err"].get<double>(), 0.01, 1e-12);
  EXPECT_NEAR(p74["F_c_ramp_rate"].get<double>(), 0.55 / 4000, 1e-15);
  EXPECT_TRUE(p74["nu_shear"].is_null()) << "no shear runs at phi = 0.74";
  EXPECT_EQ(p74["fixed_force"].size(), 3u) << "one from rest, two held";
  EXPECT_NEAR(p78["F_c"].get<double>(), 0.3, 1e-12);
  EXPECT_NEAR(p78["nu_cosine"].get<double>(), 0.3 * 18 / 0.4, 1e-9);
  // nu_shear is the shear fit's gamma-dot -> 0 extrapolation of the same point.
  EXPECT_EQ(p78["nu_shear"], fit["theory"]["nu_measured"]);
  EXPECT_EQ(p78["nu_shear_err"], fit["theory"]["nu_measured_err"]);
  EXPECT_NEAR(p78["ratio"].get<double>(), p78["nu_cosine"].get<double>() / p78["nu_shear"].get<double>(), 1e-12);
  EXPECT_TRUE(p78["ratio_err"].is_number());
}

TEST_F(WgsimCritical, UniversalityFitsBOverThePoints) {
  const Outcome o = run("--universality" + cosine_point(0.78, 0.3) + cosine_point(0.74, 0.2) + shear_point(0.78));
  ASSERT_EQ(o.code, 0) << o.err;
  const json u = json::parse(o.out);
  EXPECT_EQ(u["kind"], "universality");
  EXPECT_TRUE(u["L"].is_null());
  EXPECT_EQ(u["points_used"], 2);
  EXPECT_EQ(u["points"].size(), 2u);
  EXPECT_TRUE(u["B"].is_number());
  EXPECT_TRUE(u["B_err"].is_number());
  EXPECT_TRUE(u["chi2_dof"].is_number());
  EXPECT_EQ(u["B_paper"], 0.2);
  EXPECT_EQ(u["B_paper_err"], 0.02);
}

TEST_F(WgsimCritical, PlainFitOnACosineRunSaysToUseCritical) {
  const Outcome o = run(cosine_point(0.78, 0.3));
  EXPECT_EQ(o.code, 2) << o.err;
  EXPECT_TRUE(o.out.empty()) << o.out;
  EXPECT_NE(o.err.find("a cosine run"), std::string::npos) << o.err;
  EXPECT_NE(o.err.find("--critical"), std::string::npos) << o.err;
}

TEST_F(WgsimCritical, NoCosineRunOrNoFcIsExitOne) {
  Outcome o = run("--critical" + shear_point(0.78));
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.err.find("none of the files is a cosine run"), std::string::npos) << o.err;

  synth::CosineRun flowing = synth::ramp_run(1, 0.6, 0.05, 4000, 0.3);
  flowing.arrested = false;
  const std::string f = cat({" ", write("flowing.json", synth::cosine_result(flowing))});
  o = run("--critical" + f);
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.err.find("phi = 0.78, eps = 0.05, L = 18: no run held after a flowing start and no ramp run "
                       "arrested after flowing"),
            std::string::npos)
      << o.err;
  EXPECT_TRUE(json::parse(o.out)["points"][0]["F_c"].is_null()) << "the document is still printed";
  o = run("--universality" + f);
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.err.find("B is not determined"), std::string::npos) << o.err;
}

TEST_F(WgsimCritical, ARampFollowedByAHoldIsStillARamp) {
  // From 0.1 to 0 over 2000 tau in a run of 2100 tau, arrested at t = 1500 tau: F_c_ramp = F(t_a) = 0.025.
  synth::CosineRun r = synth::ramp_run(1, 0.1, 0.0, 2000, 0.025);
  r.time = 2100;
  const Outcome o = run(cat({"--critical ", write("ramp-hold.json", synth::cosine_result(r))}));
  ASSERT_EQ(o.code, 0) << o.err;
  EXPECT_EQ(o.err.find("no decreasing-ramp runs"), std::string::npos) << o.err;
  const json p = json::parse(o.out)["points"][0];
  EXPECT_EQ(p["reading"], "ramp");
  EXPECT_NEAR(p["F_c"].get<double>(), 0.025, 1e-12);
  EXPECT_EQ(p["runs"]["ramp"], 1);
}

TEST_F(WgsimCritical, BadCombinationsAndBadFilesAreReported) {
  const std::string files = cosine_point(0.78, 0.3);
  Outcome o = run("--critical --universality" + files);
  EXPECT_EQ(o.code, 2) << o.err;
  o = run("--critical --table" + files);
  EXPECT_EQ(o.code, 2) << o.err;
  json broken = synth::cosine_result(synth::ramp_run(1, 0.6, 0.05, 4000, 0.3));
  broken["summary"]["arrest"].erase("force");
  o = run("--critical " + write("broken.json", broken));
  EXPECT_EQ(o.code, 1);
  EXPECT_NE(o.err.find("broken.json: not a wgsim result: summary.arrest.force: is missing"), std::string::npos)
      << o.err;
}
