// GET /v1/stress-flow through a real daemon: short stress runs (held from rest and after a flowing start, at a
// stress below and one above the flow stress) and shear runs of the same point are simulated by the daemon's
// workers; the document served must be the analysis library's own document of the stored results (what
// `wgsim fit --stress` writes for them), with the rate-controlled fit of the shear runs beside it; the run
// filters select among the stress runs, extended held runs are read at their longest hold, and bad points are
// refused naming the field.
#include <gtest/gtest.h>

#include <set>

#include "test_support.h"
#include "wetgran/analysis.h"

using namespace wgtest;
using namespace std::chrono_literals;
namespace wa = wetgran::analysis;

namespace {

// From rest: at 0.02 the packing yields a little and arrests at t = 0, at 0.3 it flows (L = 10, 60 tau:
// ~0.2 s each).
const nlohmann::json kRestSweep = {{"protocol", "stress"}, {"phi", 0.8},       {"eps", 0.05},
                                   {"L", 10},              {"stress", {0.02, 0.3}}, {"time", 60},
                                   {"time_skip", 20},      {"snapshots", 5},   {"arrest_window", 10},
                                   {"seeds", {1, 2}}};
// After a flowing start (0.4 lowered within 10 tau): at 0.02 the flow stops, at 0.3 it goes on.
nlohmann::json flow_sweep() {
  nlohmann::json s = kRestSweep;
  s["stress_start"] = 0.4;
  s["ramp_time"] = 10;
  return s;
}
// Shear runs of the same point at three rates: their fit is shear_fit.
const nlohmann::json kShearSweep = {{"phi", 0.8},      {"eps", 0.05},      {"L", 10},
                                    {"shear_rate", {0.05, 0.1, 0.2}}, {"strain", 2}, {"strain_skip", 0.5},
                                    {"snapshots", 10}, {"seeds", {1, 2, 3}}};

nlohmann::json submit_and_wait(const Client& c, const nlohmann::json& body) {
  auto r = c.post_json("/v1/sweeps", body);
  EXPECT_EQ(r.status, 202) << r.body;
  const nlohmann::json sweep = r.json();
  EXPECT_TRUE(wait_for([&] { return c.get("/v1/sweeps/" + sweep["id"].get<std::string>() + "?runs=false").json().value("finished", false); }, 120s))
      << "sweep " << sweep["id"] << " did not finish";
  return sweep;
}

nlohmann::json result_of(const Client& c, const nlohmann::json& run) {
  auto res = c.get("/v1/runs/" + run["id"].get<std::string>() + "/result");
  EXPECT_EQ(res.status, 200) << res.body;
  return res.json();
}

}  // namespace

TEST(StressFlow, ServesTheFlowCurveOfTheStoredStressRunsWithTheShearFitBeside) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  auto none = c.get("/v1/stress-flow?phi=0.8&eps=0.05&L=10");
  EXPECT_EQ(none.status, 404) << none.body;
  EXPECT_EQ(none.json()["field"], "phi") << none.body;

  const nlohmann::json rest = submit_and_wait(c, kRestSweep), flow = submit_and_wait(c, flow_sweep()),
                       shear = submit_and_wait(c, kShearSweep);

  // The analysis library's document of the stored results.
  std::vector<wa::StressDigest> stress;
  for (const auto* sweep : {&rest, &flow})
    for (const auto& run : (*sweep)["runs"]) stress.push_back(wa::stress_digest_from_result(result_of(c, run), run["id"]));
  const wa::FitOptions opt;
  std::vector<wa::RunDigest> shear_runs;
  for (const auto& run : shear["runs"]) shear_runs.push_back(wa::digest_run(result_of(c, run), opt.filter, run["id"]));
  wa::StressFlowCurve expected = wa::stress_flow_curve({0.8, 0.05, 10}, stress);
  wa::add_shear_fit(expected, shear_runs, opt);
  ASSERT_TRUE(expected.shear_fit.has_value());

  auto r = c.get("/v1/stress-flow?phi=0.8&eps=0.05&L=10");
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json(), wa::to_json(expected));
  const wa::StressFlowCurve got = wa::stress_flow_curve_from_json(r.json());
  // Both thresholds bracketed by the two held stresses, from rest and after flow alike.
  ASSERT_EQ(got.from_rest.size(), 2u) << r.body;
  ASSERT_EQ(got.after_flow.size(), 2u) << r.body;
  EXPECT_EQ(got.from_rest[0].arrested.size(), 2u) << r.body;
  EXPECT_EQ(got.from_rest[1].flowing, 2) << r.body;
  EXPECT_GT(got.from_rest[1].shear_rate.value, 0.05) << r.body;
  EXPECT_EQ(got.yield.below, 0.02);
  EXPECT_EQ(got.yield.above, 0.3);
  EXPECT_EQ(got.arrest.below, 0.02);
  EXPECT_EQ(got.arrest.above, 0.3);
  ASSERT_TRUE(got.ratio.has_value());
  EXPECT_DOUBLE_EQ(*got.ratio, 1.0);
  ASSERT_TRUE(got.shear_fit.has_value());
  EXPECT_TRUE((*got.shear_fit)["sigma_a"].is_number()) << got.shear_fit->dump();
  EXPECT_EQ((*got.shear_fit)["runs"]["used"], 9);

  // The run filters choose among the stress runs: one sweep, the flowing start's ramp only.
  auto only_flow = c.get("/v1/stress-flow?phi=0.8&eps=0.05&L=10&sweep=" + flow["id"].get<std::string>());
  ASSERT_EQ(only_flow.status, 200) << only_flow.body;
  EXPECT_TRUE(only_flow.json()["from_rest"].empty()) << only_flow.body;
  EXPECT_EQ(only_flow.json()["after_flow"].size(), 2u) << only_flow.body;
  EXPECT_EQ(only_flow.json()["sigma_y"]["below"], nullptr);
  // Another point has no stress runs.
  auto other = c.get("/v1/stress-flow?phi=0.8&eps=0.05&L=12");
  EXPECT_EQ(other.status, 404) << other.body;
}

// Held stresses extended to a longer hold (POST /v1/runs/{id}/extend): sigma_y is read at the longest hold,
// each trajectory once (by its extension), and is converged when no verdict at its ends changes from half that
// hold; a trajectory left at the shorter hold is unknown there and keeps its level out of the bracket.
TEST(StressFlow, ThresholdsAreReadAtTheLongestHoldOfTheExtendedTrajectories) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  const nlohmann::json rest = submit_and_wait(c, kRestSweep);
  auto r = c.get("/v1/stress-flow?phi=0.8&eps=0.05&L=10");
  ASSERT_EQ(r.status, 200) << r.body;
  nlohmann::json y = r.json()["sigma_y"];
  EXPECT_EQ(y["hold"], 60) << y.dump();
  EXPECT_EQ(y["trajectories"].size(), 4u) << y.dump();
  ASSERT_EQ(y["above"], 0.3) << y.dump();
  ASSERT_EQ(y["below"], 0.02) << y.dump();
  EXPECT_EQ(y["converged"], true) << "arrested at once, flowing throughout: " << y.dump();

  // The flowing trajectories (0.3) extended to 120 tau; seed 1 first, alone.
  std::vector<std::string> flowing;
  for (const auto& run : rest["runs"])
    if (run["params"]["stress"] == 0.3) flowing.push_back(run["id"]);
  ASSERT_EQ(flowing.size(), 2u);
  std::vector<std::string> children;
  for (const auto& id : flowing) {
    auto e = c.post_json("/v1/runs/" + id + "/extend", {{"time", 120}});
    ASSERT_EQ(e.status, 201) << e.body;
    children.push_back(e.json()["id"]);
    ASSERT_EQ(wait_state(c, children.back(), {"done", "failed"})["state"], "done");
    r = c.get("/v1/stress-flow?phi=0.8&eps=0.05&L=10");
    ASSERT_EQ(r.status, 200) << r.body;
    y = r.json()["sigma_y"];
    EXPECT_EQ(y["hold"], 120) << y.dump();
    if (children.size() == 1) {
      // the other seed flowed to 60 only: 0.3 has no verdict at 120, so no flowing end yet
      EXPECT_EQ(y["above"], nullptr) << y.dump();
      EXPECT_EQ(y["converged"], false) << y.dump();
    }
  }
  EXPECT_EQ(y["above"], 0.3) << y.dump();
  EXPECT_EQ(y["below"], 0.02) << y.dump();
  EXPECT_EQ(y["converged"], true) << "0.3 still flows at 120 tau: " << y.dump();
  std::set<std::string> runs;
  for (const auto& t : y["trajectories"])
    if (t["stress"] == 0.3) {
      runs.insert(t["run"].get<std::string>());
      EXPECT_EQ(t["hold"], 120) << t.dump();
      EXPECT_EQ(t["verdict"], "flowing") << t.dump();
    }
  EXPECT_EQ(runs, std::set<std::string>(children.begin(), children.end())) << "each trajectory by its extension";
  const nlohmann::json high = r.json()["from_rest"][1];
  EXPECT_EQ(high["flowing"], 2) << "a trajectory counts once: " << high.dump();

  // The document is the analysis library's of the stored results, the extended runs superseded by their
  // continuations (docs/analysis.md, Which runs an analysis takes).
  std::vector<wa::StressDigest> stress;
  for (const auto& run : rest["runs"])
    if (run["params"]["stress"] != 0.3) stress.push_back(wa::stress_digest_from_result(result_of(c, run), run["id"]));
  for (const auto& id : children)
    stress.push_back(wa::stress_digest_from_result(c.get("/v1/runs/" + id + "/result").json(), id));
  EXPECT_EQ(r.json(), wa::to_json(wa::stress_flow_curve({0.8, 0.05, 10}, stress)));
}

TEST(StressFlow, APointOutOfRangeOrMissingIsRefusedNamingTheField) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  struct Case {
    const char* target;
    int status;
    const char* field;
  };
  for (const Case& k : {Case{"/v1/stress-flow?eps=0.05&L=10", 400, "phi"}, Case{"/v1/stress-flow?phi=0.8&L=10", 400, "eps"},
                        Case{"/v1/stress-flow?phi=0.8&eps=0.05", 400, "L"},
                        Case{"/v1/stress-flow?phi=1.5&eps=0.05&L=10", 422, "phi"},
                        Case{"/v1/stress-flow?phi=0.8&eps=0.05&L=1", 422, "L"},
                        Case{"/v1/stress-flow?phi=abc&eps=0.05&L=10", 400, "phi"},
                        Case{"/v1/stress-flow?phi=0.8&eps=0.05&L=10&filter=local", 400, "filter"}}) {
    auto r = c.get(k.target);
    EXPECT_EQ(r.status, k.status) << k.target << ": " << r.body;
    EXPECT_EQ(r.json()["field"], k.field) << k.target << ": " << r.body;
    if (k.status == 422) {
      EXPECT_TRUE(r.json()["allowed"].is_string()) << r.body;
    }
  }
}
