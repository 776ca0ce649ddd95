// Critical-force studies through a real daemon on tiny cosine runs (L 8, a ramp of 100 tau, holds of 40 tau:
// about 0.1-0.2 CPU s each) and a loose target (the starting bracket [F, 3F] has relative width 1, so a few
// planning passes end the study): a study that converges with its holds extended (continuations, counted once), one
// whose budget is spent, one refused a batch by the admission limits, a restart in the middle, and the
// request's errors.
#include <gtest/gtest.h>

#include <set>

#include "test_support.h"
#include "wetgran/run/run_cost.h"
#include "wetgran/run/run_spec.h"

using namespace wgtest;
using namespace std::chrono_literals;

namespace {

nlohmann::json tiny_critical_study(double budget) {
  return {{"kind", "critical_force"},
          {"point", {{"phi", 0.8}, {"eps", 0.05}, {"L", 8}, {"snapshots", 5}, {"arrest_window", 20}}},
          {"target", {{"bracket_rel_width", 1.0}}},
          {"budget", {{"cpu_seconds", budget}}},
          {"design",
           {{"seeds", 2}, {"ramp_force_start", 0.2}, {"ramp_time", 100}, {"hold_time", 40}, {"hold_ramp_time", 20}}}};
}

nlohmann::json wait_finished(const Client& c, const std::string& id, std::chrono::seconds timeout = 90s) {
  nlohmann::json last;
  wait_for(
      [&] {
        last = c.get("/v1/studies/" + id).json();
        return last.value("state", "running") != "running";
      },
      timeout);
  return last;
}

// The runs of a study document by id.
std::map<std::string, nlohmann::json> runs_by_id(const nlohmann::json& study) {
  std::map<std::string, nlohmann::json> out;
  for (const auto& r : study["runs"]) out[r["id"]] = r;
  return out;
}

}  // namespace

TEST(CriticalStudies, ConvergesWithExtendedHoldsCountedOnce) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/studies", tiny_critical_study(1000));
  ASSERT_EQ(r.status, 202) << r.body;
  const std::string id = r.json()["id"];
  EXPECT_EQ(r.json()["kind"], "critical_force");
  ASSERT_EQ(r.json()["runs"].size(), 1u);  // the range ramp
  EXPECT_EQ(r.json()["decisions"][0]["action"], "ramp");

  const auto s = wait_finished(c, id);
  ASSERT_EQ(s["state"], "met") << s.dump(1) << d.log();
  const double lo = s["bracket"]["lo"], hi = s["bracket"]["hi"], F_c = s["F_c"], err = s["F_c_err"];
  EXPECT_LT(lo, hi);
  EXPECT_LE((hi - lo) / ((hi + lo) / 2), 1.0 + 1e-12);
  EXPECT_DOUBLE_EQ(F_c, (lo + hi) / 2);
  EXPECT_GE(err, (hi - lo) / 2);
  EXPECT_GE(s["converged_hold"].get<double>(), 80);  // 40 tau doubled once at least
  EXPECT_EQ(s["converged_hold"], s["hold"]);
  EXPECT_EQ(s["decisions"].back()["state"], "met");
  ASSERT_FALSE(s["history"].empty());
  EXPECT_DOUBLE_EQ(s["history"].back()["lo"].get<double>(), lo);

  // The held forces' survival curves: at the bracket's ends, 2 seeds each.
  std::map<double, nlohmann::json> forces;
  for (const auto& f : s["forces"]) forces[f["force"].get<double>()] = f;
  ASSERT_TRUE(forces.count(lo) && forces.count(hi)) << s["forces"].dump(1);
  for (double f : {lo, hi}) {
    EXPECT_EQ(forces[f]["trajectories"], 2) << f;
    const auto& curve = forces[f]["survival"];
    EXPECT_EQ(curve[0]["time"], 0);
    for (std::size_t k = 1; k < curve.size(); ++k) {
      EXPECT_GT(curve[k]["time"].get<double>(), curve[k - 1]["time"].get<double>());
      EXPECT_LE(curve[k]["flowing"].get<double>(), curve[k - 1]["flowing"].get<double>());
    }
    EXPECT_EQ(curve.back()["time"], forces[f]["observed_to"]);
  }
  EXPECT_LT(forces[lo]["survival"].back()["flowing"].get<double>(), 0.5 + 1e-12);  // arrested at the lower end
  EXPECT_GE(forces[hi]["survival"].back()["flowing"].get<double>(), 0.5);          // flowing at the upper end

  // Extensions: each continues its parent (a study run) from its final checkpoint, and the study's CPU counts
  // each trajectory once.
  const auto runs = runs_by_id(s);
  int extended = 0;
  double all = 0, once = 0;
  std::set<std::string> parents;
  for (const auto& [rid, run] : runs)
    if (run["parent"].is_string()) parents.insert(run["parent"]);
  for (const auto& [rid, run] : runs) {
    ASSERT_EQ(run["state"], "done") << run.dump();
    all += run["cpu_seconds"].get<double>();
    if (!parents.count(rid)) once += run["cpu_seconds"].get<double>();
    if (!run["parent"].is_string()) continue;
    ++extended;
    const std::string parent = run["parent"];
    ASSERT_TRUE(runs.count(parent)) << "the parent is a run of the study";
    EXPECT_EQ(run["params"]["force_amplitude"], runs.at(parent)["params"]["force_amplitude"]);
    EXPECT_EQ(run["params"]["seed"], runs.at(parent)["params"]["seed"]);
    EXPECT_GT(run["params"]["time"].get<double>(), runs.at(parent)["params"]["time"].get<double>());
    const auto result = c.get("/v1/runs/" + rid + "/result").json();
    EXPECT_EQ(result["provenance"]["continued_from"], parent) << d.log();
    // The continuation's CPU time is the whole trajectory's.
    EXPECT_GE(run["cpu_seconds"].get<double>(), runs.at(parent)["cpu_seconds"].get<double>());
  }
  EXPECT_GT(extended, 0) << s.dump(1);
  EXPECT_NEAR(s["cpu_spent"].get<double>(), once, 1e-9);
  EXPECT_LT(once, all);
  bool extend_decision = false;
  for (const auto& dc : s["decisions"]) extend_decision |= dc["action"] == "extend";
  EXPECT_TRUE(extend_decision);

  // The list shows the kind and the bracket.
  auto list = c.get("/v1/studies").json();
  ASSERT_EQ(list["studies"].size(), 1u);
  EXPECT_EQ(list["studies"][0]["kind"], "critical_force");
  EXPECT_EQ(list["studies"][0]["F_c"], s["F_c"]);
}

// A budget of the range ramp's estimated CPU time pays for nothing after it: the two held runs of the
// starting bracket are priced above what is left.
TEST(CriticalStudies, ABudgetOfTheRampIsSpent) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  auto body = tiny_critical_study(0);
  nlohmann::json ramp = body["point"], held = body["point"];
  ramp.update({{"protocol", "cosine"}, {"force_start", 0.2}, {"force_amplitude", 0}, {"ramp_time", 100},
               {"time", 100}, {"time_skip", 0}, {"seed", 1}});
  held.update({{"protocol", "cosine"}, {"force_start", 0.2}, {"force_amplitude", 0.1}, {"ramp_time", 20},
               {"time", 60}, {"time_skip", 20}, {"seed", 1}});
  const double ramp_cpu = wetgran::estimate_cost(wetgran::run_spec_from_json(ramp)).cpu_seconds;
  const double held_cpu = wetgran::estimate_cost(wetgran::run_spec_from_json(held)).cpu_seconds;
  ASSERT_LT(ramp_cpu, 2 * held_cpu) << "the two first held runs must cost more than the ramp";
  body["budget"]["cpu_seconds"] = ramp_cpu * (1 + 1e-9);
  auto r = c.post_json("/v1/studies", body);
  ASSERT_EQ(r.status, 202) << r.body;
  const auto s = wait_finished(c, r.json()["id"]);
  EXPECT_EQ(s["state"], "budget_spent") << s.dump(1);
  EXPECT_NE(s["reason"].get<std::string>().find("budget"), std::string::npos) << s["reason"];
  EXPECT_EQ(s["counts"]["done"], 1);  // the ramp, and no run beyond it
  EXPECT_EQ(s["F_c"], nullptr);

  // A budget below the ramp's estimate is refused before anything is stored.
  body["budget"]["cpu_seconds"] = ramp_cpu / 2;
  const Response low = c.post_json("/v1/studies", body);
  EXPECT_EQ(low.status, 422) << low.body;
  EXPECT_EQ(low.json()["field"], "budget.cpu_seconds") << low.body;
  EXPECT_EQ(c.get("/v1/studies").json()["studies"].size(), 1u);
}

// A critical-force study's runs count against the admission limits as one sweep: with at most 3 runs a sweep,
// the ramp and the two first held runs are admitted, the next batch is not.
TEST(CriticalStudies, ABatchOverTheSweepLimitEndsItOutOfReach) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2", "--max-sweep-runs", "3"});
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/studies", tiny_critical_study(1000));
  ASSERT_EQ(r.status, 202) << r.body;
  const auto s = wait_finished(c, r.json()["id"]);
  EXPECT_EQ(s["state"], "out_of_reach") << s.dump(1);
  EXPECT_NE(s["reason"].get<std::string>().find("admission limits"), std::string::npos) << s["reason"];
  EXPECT_EQ(s["runs"].size(), 3u);
}

// The daemon is killed once the study has held runs done; a new daemon on the same store finishes it from its
// stored runs.
TEST(CriticalStudies, SurvivesAKillInTheMiddle) {
  TempDir dir;
  std::string id;
  {
    Daemon d(dir, {"--workers", "1"});
    d.start();
    auto c = d.client();
    auto r = c.post_json("/v1/studies", tiny_critical_study(1000));
    ASSERT_EQ(r.status, 202) << r.body;
    id = r.json()["id"];
    ASSERT_TRUE(wait_for([&] { return c.get("/v1/studies/" + id).json()["counts"]["done"].get<int>() >= 3; }, 60s));
    d.kill9();
  }
  std::map<std::string, nlohmann::json> done_before;  // finished_at of the runs done before the kill
  {
    Daemon peek(dir, {"--workers", "0"});
    peek.start();
    for (const auto& [rid, run] : runs_by_id(peek.client().get("/v1/studies/" + id).json()))
      if (run["state"] == "done") done_before[rid] = run["finished_at"];
    EXPECT_EQ(peek.terminate(), 0);
  }
  ASSERT_GE(done_before.size(), 3u);
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  const auto before = c.get("/v1/studies/" + id).json();
  EXPECT_EQ(before["state"], "running") << before.dump(1);
  const auto s = wait_finished(c, id);
  EXPECT_EQ(s["state"], "met") << s.dump(1);
  EXPECT_GT(s["runs"].size(), before["runs"].size());
  // The runs done before the kill are kept as they were, not computed again.
  const auto after = runs_by_id(s);
  for (const auto& [rid, finished_at] : done_before) {
    ASSERT_TRUE(after.count(rid)) << rid;
    EXPECT_EQ(after.at(rid)["finished_at"], finished_at) << rid;
  }
}

TEST(CriticalStudies, RequestErrorsNameTheField) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  const auto expect_error = [&](nlohmann::json body, int status, const std::string& field) {
    const Response r = c.post_json("/v1/studies", body);
    EXPECT_EQ(r.status, status) << body.dump() << " -> " << r.body;
    EXPECT_EQ(r.json().value("field", ""), field) << r.body;
    EXPECT_FALSE(r.json().value("allowed", "").empty()) << r.body;
  };
  const nlohmann::json body = tiny_critical_study(1000);
  struct Bad {
    const char* pointer;  // JSON pointer into the body
    nlohmann::json value;
    int status;
    const char* field;
  };
  const std::vector<Bad> cases = {
      {"/kind", "critical", 422, "kind"},
      {"/point/time", 10, 422, "point.time"},
      {"/point/protocol", "shear", 400, "point.protocol"},
      {"/point/phi", 2, 422, "point.phi"},
      {"/point/snapshots", 1, 422, "point.snapshots"},
      {"/target/bracket_rel_width", 2, 422, "target.bracket_rel_width"},
      {"/design/seeds", 0, 422, "design.seeds"},
      {"/design/hold_time", 5, 422, "design.hold_time"},  // not above the arrest window
      {"/design/ramp_time", -1, 422, "design.ramp_time"},
      {"/design/shear_rates", {0.1, 0.2}, 422, "design.shear_rates"},
      {"/budget/cpu_seconds", 1e9, 422, "budget.cpu_seconds"},
  };
  for (const auto& b : cases) {
    nlohmann::json bad = body;
    bad[nlohmann::json::json_pointer(b.pointer)] = b.value;
    expect_error(bad, b.status, b.field);
  }
  EXPECT_TRUE(c.get("/v1/studies").json()["studies"].empty());
  // A sigma_a study says its kind, and takes "kind": "sigma_a".
  nlohmann::json sigma = {{"kind", "sigma_a"},
                          {"point", {{"phi", 0.7}, {"eps", 0.05}, {"L", 8}, {"strain", 1}, {"strain_skip", 0.5}}},
                          {"target", {{"sigma_a_rel_err", 0.5}}},
                          {"budget", {{"cpu_seconds", 1000}}}};
  const Response ok = c.post_json("/v1/studies", sigma);
  ASSERT_EQ(ok.status, 202) << ok.body;
  EXPECT_EQ(ok.json()["kind"], "sigma_a");
}
