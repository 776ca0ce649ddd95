// GET /v1/critical-forces and /v1/universality through a real daemon: small ramp runs of the cosine
// protocol and shear runs of the same point are simulated by the daemon's workers; the documents served
// must be the analysis library's own documents of the stored results (the same numbers as
// `wgsim fit --critical`), with nu_shear from the shear runs, and the query parameters checked.
#include <gtest/gtest.h>

#include <cmath>

#include "test_support.h"
#include "wetgran/analysis.h"

using namespace wgtest;
using namespace std::chrono_literals;
namespace wa = wetgran::analysis;

namespace {

// Two seeds of a decreasing ramp that arrests well before the end (L = 10, a few hundred tau: ~0.5 s each).
const nlohmann::json kRampSweep = {{"protocol", "cosine"}, {"phi", 0.8},        {"eps", 0.05},
                                   {"L", 10},              {"force_start", 0.2}, {"force_amplitude", 0},
                                   {"ramp_time", 300},     {"time", 300},        {"time_skip", 0},
                                   {"snapshots", 5},       {"arrest_window", 10}, {"seeds", {1, 2}}};
// Two seeds held at a fixed force after a flowing start (0.25 lowered within 20 tau): at 0.01 they arrest,
// at 0.2 they flow to the end. The bracket [0.01, 0.2] is the sustained reading (~1 s each).
const nlohmann::json kHeldSweep = {{"protocol", "cosine"}, {"phi", 0.8},         {"eps", 0.05},
                                   {"L", 10},              {"force_start", 0.25}, {"force_amplitude", {0.01, 0.2}},
                                   {"ramp_time", 20},      {"time", 300},        {"time_skip", 0},
                                   {"snapshots", 5},       {"arrest_window", 10}, {"seeds", {1, 2}}};
// Shear runs of the same point at three rates: the fit's nu_measured is nu_shear.
const nlohmann::json kShearSweep = {{"phi", 0.8},      {"eps", 0.05},      {"L", 10},
                                    {"shear_rate", {0.05, 0.1, 0.2}}, {"strain", 2}, {"strain_skip", 0.5},
                                    {"snapshots", 10}, {"seeds", {1, 2, 3}}};

void wait_sweep(const Client& c, const std::string& id) {
  ASSERT_TRUE(wait_for([&] { return c.get("/v1/sweeps/" + id + "?runs=false").json().value("finished", false); }, 120s))
      << "sweep " << id << " did not finish";
}

}  // namespace

TEST(CriticalForces, ServeTheAnalysisOfTheStoredCosineRunsWithNuShear) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  // Before any cosine run: an empty list, and a universality document without B.
  auto empty = c.get("/v1/critical-forces");
  ASSERT_EQ(empty.status, 200) << empty.body;
  EXPECT_TRUE(empty.json()["points"].empty());
  auto none = c.get("/v1/universality");
  ASSERT_EQ(none.status, 200) << none.body;
  EXPECT_TRUE(none.json()["B"].is_null()) << none.body;

  auto ramps = c.post_json("/v1/sweeps", kRampSweep);
  ASSERT_EQ(ramps.status, 202) << ramps.body;
  auto held = c.post_json("/v1/sweeps", kHeldSweep);
  ASSERT_EQ(held.status, 202) << held.body;
  auto shear = c.post_json("/v1/sweeps", kShearSweep);
  ASSERT_EQ(shear.status, 202) << shear.body;
  const nlohmann::json ramp_sweep = ramps.json(), held_sweep = held.json(), shear_sweep = shear.json();
  wait_sweep(c, ramp_sweep["id"]);
  wait_sweep(c, held_sweep["id"]);
  wait_sweep(c, shear_sweep["id"]);

  // The analysis library's documents of the stored results.
  std::vector<wa::CosineDigest> cosine;
  for (const auto* sweep : {&ramp_sweep, &held_sweep})
    for (const auto& run : (*sweep)["runs"]) {
      auto res = c.get("/v1/runs/" + run["id"].get<std::string>() + "/result");
      ASSERT_EQ(res.status, 200) << res.body;
      ASSERT_EQ(res.json()["status"], "ok") << res.body;
      cosine.push_back(wa::cosine_digest_from_result(res.json(), run["id"]));
    }
  std::vector<wa::RunDigest> shear_runs;
  wa::FitOptions opt;
  opt.bootstrap_replicas = 0;
  for (const auto& run : shear_sweep["runs"]) {
    auto res = c.get("/v1/runs/" + run["id"].get<std::string>() + "/result");
    ASSERT_EQ(res.status, 200) << res.body;
    shear_runs.push_back(wa::digest_run(res.json(), opt.filter, run["id"]));
  }
  std::vector<std::string> warnings;
  const auto nu = wa::shear_nu_of_runs(shear_runs, opt, warnings);
  ASSERT_TRUE(nu.has_value()) << (warnings.empty() ? "" : warnings.front());
  const wa::CriticalForce expected = wa::critical_force(cosine, nu);
  ASSERT_TRUE(expected.has_F_c()) << "the ramps must arrest: " << wa::to_json(expected).dump();

  auto r = c.get("/v1/critical-forces?phi=0.8&eps=0.05&L=10");
  ASSERT_EQ(r.status, 200) << r.body;
  const auto points = r.json()["points"];
  ASSERT_EQ(points.size(), 1u) << r.body;
  const auto got = wa::critical_force_from_json(points[0]);
  // The sustained reading is the served F_c: the held runs' bracket [0.01, 0.2], both seeds alike.
  EXPECT_EQ(points[0]["reading"], "sustained") << r.body;
  EXPECT_EQ(got.runs_used, 4);
  EXPECT_DOUBLE_EQ(got.sustained.F_low, 0.01);
  EXPECT_DOUBLE_EQ(got.sustained.F_high, 0.2);
  EXPECT_DOUBLE_EQ(got.F_c, 0.105);
  EXPECT_DOUBLE_EQ(got.F_c_err, 0.095);
  EXPECT_DOUBLE_EQ(got.F_c, expected.F_c);
  // The ramps' reading beside it, labelled, with its rate.
  EXPECT_DOUBLE_EQ(got.F_c_ramp, expected.F_c_ramp);
  EXPECT_TRUE(std::isfinite(got.F_c_ramp)) << r.body;
  EXPECT_DOUBLE_EQ(got.F_c_ramp_rate, 0.2 / 300);
  EXPECT_DOUBLE_EQ(got.F_c_err, expected.F_c_err);
  EXPECT_DOUBLE_EQ(got.nu_cosine, expected.F_c * 10 / (8 * 0.05));
  EXPECT_DOUBLE_EQ(got.nu_shear, nu->value);
  EXPECT_DOUBLE_EQ(got.ratio, expected.ratio);
  EXPECT_TRUE(std::isfinite(got.ratio_err));
  // Other filters: the point is at L = 10 only.
  EXPECT_EQ(c.get("/v1/critical-forces?L=10").json()["points"].size(), 1u);
  EXPECT_TRUE(c.get("/v1/critical-forces?L=12").json()["points"].empty());
  EXPECT_TRUE(c.get("/v1/critical-forces?eps=0.1").json()["points"].empty());

  auto u = c.get("/v1/universality?L=10");
  ASSERT_EQ(u.status, 200) << u.body;
  const auto uj = u.json();
  const wa::Universality want = wa::universality(std::vector<wa::CriticalForce>{got}, 10.0);
  EXPECT_EQ(uj["L"], 10.0);
  ASSERT_EQ(uj["points"].size(), 1u);
  EXPECT_DOUBLE_EQ(uj["B"].get<double>(), want.B);
  EXPECT_DOUBLE_EQ(uj["B_err"].get<double>(), want.B_err);
  EXPECT_EQ(uj["points_used"], 1) << "the sustained point is fitted";
  EXPECT_EQ(uj["points"][0]["reading"], "sustained");
  EXPECT_EQ(uj["B_err_shown"], "statistical") << "one point: no chi2_dof";
  EXPECT_EQ(uj["B_paper"], 0.2);
  EXPECT_TRUE(c.get("/v1/universality?L=12").json()["points"].empty());

  // nu_shear is taken at the model the filters select: a filter of a parameter both protocols have (C) selects
  // the shear runs too; one of the cosine protocol only (force_amplitude) does not.
  nlohmann::json harder = kHeldSweep;
  harder["C"] = 20000;
  harder["seeds"] = {1};
  auto h = c.post_json("/v1/sweeps", harder);
  ASSERT_EQ(h.status, 202) << h.body;
  wait_sweep(c, h.json()["id"]);
  auto at_c = c.get("/v1/critical-forces?phi=0.8&eps=0.05&L=10&C=20000").json();
  ASSERT_EQ(at_c["points"].size(), 1u) << at_c.dump();
  EXPECT_TRUE(at_c["points"][0]["nu_shear"].is_null()) << "no shear run at C = 20000: " << at_c.dump();
  EXPECT_NE(at_c["points"][0]["warnings"].dump().find("nu_shear: no done shear run at this point"), std::string::npos)
      << at_c.dump();
  auto at_default = c.get("/v1/critical-forces?phi=0.8&eps=0.05&L=10&C=10000").json();
  ASSERT_EQ(at_default["points"].size(), 1u) << at_default.dump();
  EXPECT_DOUBLE_EQ(at_default["points"][0]["nu_shear"].get<double>(), nu->value);
  auto at_force = c.get("/v1/critical-forces?phi=0.8&eps=0.05&L=10&force_amplitude=0.2").json();
  ASSERT_EQ(at_force["points"].size(), 1u) << at_force.dump();
  EXPECT_DOUBLE_EQ(at_force["points"][0]["nu_shear"].get<double>(), nu->value);
}

TEST(CriticalForces, QueryParametersAreTheTablesAndNothingElse) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  for (const char* bad : {"/v1/critical-forces?L=1", "/v1/critical-forces?phi=0.99", "/v1/universality?L=1e9"}) {
    auto r = c.get(bad);
    EXPECT_EQ(r.status, 422) << bad << ": " << r.body;
  }
  auto r = c.get("/v1/critical-forces?phi=abc");
  EXPECT_EQ(r.status, 400) << r.body;
  EXPECT_EQ(r.json()["field"], "phi") << r.body;
  r = c.get("/v1/universality?phi=0.7");
  EXPECT_EQ(r.status, 400) << "universality takes L only: " << r.body;
  r = c.get("/v1/critical-forces?filter=local");
  EXPECT_EQ(r.status, 400) << r.body;
}

// Cosine runs of two models at one point (C 1e4 and 1e5): the critical force takes the model with most runs,
// says which and how many runs it left out, and takes nu_shear from the shear runs of that model only; the
// run filter C selects the other model, whose point then has no shear runs beside it.
TEST(CriticalForces, OneModelPerPointTheOneWithMostRuns) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  nlohmann::json hard_ramps = kRampSweep;
  hard_ramps["C"] = 1e5;
  for (const auto& body : {kHeldSweep, hard_ramps, kShearSweep}) {
    auto r = c.post_json("/v1/sweeps", body);
    ASSERT_EQ(r.status, 202) << r.body;
    wait_sweep(c, r.json()["id"]);
  }
  const auto has = [](const nlohmann::json& warnings, const std::string& part) {
    for (const auto& w : warnings)
      if (w.get<std::string>().find(part) != std::string::npos) return true;
    return false;
  };

  auto pooled = c.get("/v1/critical-forces?phi=0.8&eps=0.05&L=10");
  ASSERT_EQ(pooled.status, 200) << pooled.body;
  ASSERT_EQ(pooled.json()["points"].size(), 1u) << pooled.body;
  const auto p = pooled.json()["points"][0];
  EXPECT_EQ(p["runs"]["total"], 4) << p.dump();  // the 4 held runs of C 1e4, not the 2 ramps of C 1e5
  EXPECT_EQ(p["reading"], "sustained") << p.dump();
  EXPECT_TRUE(has(p["warnings"], "2 cosine runs of 1 other models left out")) << p["warnings"].dump();
  EXPECT_TRUE(has(p["warnings"], "C = 10000")) << p["warnings"].dump();
  EXPECT_TRUE(p["nu_shear"].is_number()) << p.dump();

  auto hard = c.get("/v1/critical-forces?phi=0.8&eps=0.05&L=10&C=100000");
  ASSERT_EQ(hard.status, 200) << hard.body;
  ASSERT_EQ(hard.json()["points"].size(), 1u) << hard.body;
  const auto h = hard.json()["points"][0];
  EXPECT_EQ(h["runs"]["total"], 2) << h.dump();
  EXPECT_EQ(h["reading"], "ramp") << h.dump();
  EXPECT_FALSE(has(h["warnings"], "other models left out")) << h["warnings"].dump();
  EXPECT_TRUE(h["nu_shear"].is_null()) << h.dump();  // the shear runs are of C 1e4
  EXPECT_TRUE(has(h["warnings"], "no done shear run")) << h["warnings"].dump();
}
