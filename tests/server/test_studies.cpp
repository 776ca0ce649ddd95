// Studies through a real daemon on tiny runs: a loose target that is met, a tiny budget that is spent, a
// restart in the middle, the uniform strategy from a seed block, cancel (keeping the runs a sweep shares), and
// the request's errors.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>

#include "test_support.h"
#include "wetgran/run/run_cost.h"
#include "wetgran/run/run_spec.h"

using namespace wgtest;
using namespace std::chrono_literals;

namespace {

// Tiny runs (L 8, strain 1) at the rates 0.05, 0.1, 0.2; every snapshot accepted (threshold 1000), so each
// run gives a value.
nlohmann::json tiny_study(nlohmann::json target, double budget) {
  return {{"point", {{"phi", 0.7}, {"eps", 0.05}, {"L", 8}, {"strain", 1}, {"strain_skip", 0.5}, {"snapshots", 5}}},
          {"target", std::move(target)},
          {"budget", {{"cpu_seconds", budget}}},
          {"design", {{"shear_rates", {0.05, 0.1, 0.2}}, {"seeds_per_rate", 3}}},
          {"analysis", {{"threshold", 1000}}}};
}

// Polls the study until it leaves "running"; returns its document.
nlohmann::json wait_finished(const Client& c, const std::string& id, std::chrono::seconds timeout = 180s) {
  nlohmann::json last;
  wait_for(
      [&] {
        last = c.get("/v1/studies/" + id).json();
        return last.value("state", "running") != "running";
      },
      timeout);
  return last;
}

}  // namespace

TEST(Studies, LooseTargetIsMetAndSharesRuns) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/studies", tiny_study({{"sigma_a_abs_err", 10}}, 1000));
  ASSERT_EQ(r.status, 202) << r.body;
  const std::string id = r.json()["id"];
  EXPECT_EQ(r.header("location"), "/v1/studies/" + id);
  EXPECT_EQ(r.json()["runs"].size(), 9u);
  EXPECT_EQ(r.json()["decisions"][0]["action"], "start");

  // The study's runs are ordinary runs: posting one of them again finds it.
  nlohmann::json same = {{"phi", 0.7}, {"eps", 0.05}, {"L", 8},         {"strain", 1},
                         {"strain_skip", 0.5}, {"snapshots", 5}, {"shear_rate", 0.1}, {"seed", 2}};
  auto again = c.post_json("/v1/runs", same);
  ASSERT_LT(again.status, 300) << again.body;
  EXPECT_TRUE(again.json()["deduplicated"].get<bool>());

  const auto s = wait_finished(c, id);
  ASSERT_EQ(s["state"], "met") << s.dump(1);
  EXPECT_TRUE(s["sigma_a"].is_number());
  EXPECT_LE(s["sigma_a_err"].get<double>(), 10);
  // The study and the fit of the same runs say how their error bars differ, each naming the other.
  EXPECT_NE(s["sigma_a_method"].get<std::string>().find("GET /v1/fits"), std::string::npos) << s.dump(1);
  const auto fit = c.get("/v1/fits?phi=0.7&eps=0.05&L=8&study=" + id).json();
  EXPECT_NE(fit["sigma_a_method"].get<std::string>().find("study"), std::string::npos) << fit.dump(1);
  EXPECT_GT(s["cpu_spent"].get<double>(), 0);
  ASSERT_FALSE(s["history"].empty());
  EXPECT_EQ(s["history"].back()["runs"], 9);
  EXPECT_EQ(s["decisions"].back()["action"], "stop");
  EXPECT_EQ(s["decisions"].back()["state"], "met");
  EXPECT_EQ(s["counts"]["done"], 9);
  auto list = c.get("/v1/studies").json();
  ASSERT_EQ(list["studies"].size(), 1u);
  EXPECT_EQ(list["studies"][0]["state"], "met");
}

// The smallest budget a study is admitted with is its starting design's estimated CPU time (the cost model,
// wetgran/run/run_cost.h); the runs are charged what they measure, and a tight target spends it.
// A budget of the starting design's estimate: the study ends on its budget once the design is done, either
// spent (the runs took at least the estimate) or out of reach (the target needs more than the CPU left),
// whichever the runs' measured CPU time makes it.
TEST(Studies, TinyBudgetEndsTheStudyOnItsBudget) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  auto body = tiny_study({{"sigma_a_rel_err", 1e-4}}, 0);
  double design = 0;
  for (double rate : {0.05, 0.1, 0.2})
    for (int seed = 1; seed <= 3; ++seed) {
      nlohmann::json run = body["point"];
      run["shear_rate"] = rate;
      run["seed"] = seed;
      design += wetgran::estimate_cost(wetgran::run_spec_from_json(run)).cpu_seconds;
    }
  body["budget"]["cpu_seconds"] = design * (1 + 1e-9);
  auto r = c.post_json("/v1/studies", body);
  ASSERT_EQ(r.status, 202) << r.body;
  const auto s = wait_finished(c, r.json()["id"]);
  const std::string state = s["state"], reason = s["reason"];
  if (state == "budget_spent") {
    EXPECT_NE(reason.find("budget"), std::string::npos) << reason;
  } else {
    EXPECT_EQ(state, "out_of_reach") << s.dump(1);
    EXPECT_NE(reason.find("CPU s left"), std::string::npos) << reason;
  }
  EXPECT_EQ(s["counts"]["done"], 9) << s.dump(1);  // the starting design, and no run beyond it
  // A budget below the estimate is refused before anything is stored.
  body["budget"]["cpu_seconds"] = design / 2;
  const Response low = c.post_json("/v1/studies", body);
  EXPECT_EQ(low.status, 422) << low.body;
  EXPECT_EQ(low.json()["field"], "budget.cpu_seconds") << low.body;
  EXPECT_EQ(c.get("/v1/studies").json()["studies"].size(), 1u);
}

// The daemon stops with the starting runs queued (no workers); started again with workers, it plans the study
// from its runs in the store and finishes it.
TEST(Studies, SurvivesARestart) {
  TempDir dir;
  std::string id;
  {
    Daemon d(dir, {"--workers", "0"});
    d.start();
    auto r = d.client().post_json("/v1/studies", tiny_study({{"sigma_a_abs_err", 10}}, 1000));
    ASSERT_EQ(r.status, 202) << r.body;
    id = r.json()["id"];
    EXPECT_EQ(d.terminate(), 0);
  }
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  EXPECT_EQ(c.get("/v1/studies/" + id).json()["state"], "running");
  const auto s = wait_finished(c, id);
  EXPECT_EQ(s["state"], "met") << s.dump(1);
  EXPECT_EQ(s["counts"]["done"], 9);
}

// A uniform study from seed 1000, stopped with its starting runs queued and finished by a second daemon: the
// strategy and the seed block come back from the stored request. Every added run is the next seed at one of the
// starting rates, one rate after the other.
TEST(Studies, UniformStrategyAndSeedBlockSurviveARestart) {
  TempDir dir;
  auto body = tiny_study({{"sigma_a_rel_err", 0.2}}, 1000);
  body["design"]["strategy"] = "uniform";
  body["design"]["first_seed"] = 1000;
  std::string id;
  {
    Daemon d(dir, {"--workers", "0"});
    d.start();
    auto r = d.client().post_json("/v1/studies", body);
    ASSERT_EQ(r.status, 202) << r.body;
    const nlohmann::json created = r.json();
    id = created["id"];
    std::map<double, std::set<std::uint64_t>> start;
    for (const auto& run : created["runs"])
      start[run["params"]["shear_rate"]].insert(run["params"]["seed"].get<std::uint64_t>());
    EXPECT_EQ(start, (std::map<double, std::set<std::uint64_t>>{
                         {0.05, {1000, 1001, 1002}}, {0.1, {1000, 1001, 1002}}, {0.2, {1000, 1001, 1002}}}));
    EXPECT_EQ(d.terminate(), 0);
  }
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  const auto s = wait_finished(c, id);
  ASSERT_EQ(s["state"], "met") << s.dump(1);
  EXPECT_EQ(s["request"]["design"]["strategy"], "uniform");
  std::map<double, std::vector<std::uint64_t>> seeds;
  for (const auto& run : s["runs"])
    seeds[run["params"]["shear_rate"]].push_back(run["params"]["seed"].get<std::uint64_t>());
  ASSERT_GT(s["runs"].size(), 9u) << "the target needs no added run, so the test shows nothing";
  ASSERT_EQ(seeds.size(), 3u) << s.dump(1);  // no new rate
  std::size_t fewest = s["runs"].size(), most = 0;
  for (auto& [rate, list] : seeds) {
    std::sort(list.begin(), list.end());
    for (std::size_t k = 0; k < list.size(); ++k) EXPECT_EQ(list[k], 1000 + k) << "shear rate " << rate;
    fewest = std::min(fewest, list.size());
    most = std::max(most, list.size());
  }
  EXPECT_LE(most - fewest, 1u) << s.dump(1);
  for (const auto& dcs : s["decisions"])
    if (dcs["action"] != "start" && dcs["action"] != "stop") {
      EXPECT_EQ(dcs["action"], "seed");
      EXPECT_EQ(dcs["reason"].get<std::string>().rfind("uniform design", 0), 0u) << dcs["reason"];
    }
}

TEST(Studies, CancelKeepsRunsOthersShare) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});  // nothing runs: the runs stay queued
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/studies", tiny_study({{"sigma_a_rel_err", 0.02}}, 1000));
  ASSERT_EQ(r.status, 202) << r.body;
  const std::string id = r.json()["id"];
  // A sweep with one of the study's runs (shear rate 0.2, seed 1).
  auto sw = c.post_json("/v1/sweeps", {{"phi", 0.7}, {"eps", 0.05}, {"L", 8}, {"strain", 1}, {"strain_skip", 0.5},
                                       {"snapshots", 5}, {"shear_rate", 0.2}, {"seeds", 1}});
  ASSERT_EQ(sw.status, 202) << sw.body;
  EXPECT_EQ(sw.json()["deduplicated_runs"], 1);
  const std::string shared_run = sw.json()["runs"][0]["id"];

  auto del = c.del("/v1/studies/" + id);
  ASSERT_EQ(del.status, 200) << del.body;
  EXPECT_EQ(del.json()["changed"], 8);
  EXPECT_EQ(del.json()["shared"], 1);
  EXPECT_EQ(c.get("/v1/runs/" + shared_run).json()["state"], "queued");
  const auto s = c.get("/v1/studies/" + id).json();
  EXPECT_EQ(s["state"], "cancelled");
  EXPECT_EQ(s["counts"]["cancelled"], 8);
  EXPECT_EQ(c.del("/v1/studies/" + id).status, 409);
  EXPECT_EQ(c.del("/v1/studies/st99").status, 404);
  EXPECT_EQ(c.get("/v1/studies/st99").status, 404);
}

TEST(Studies, BadRequestsNameTheField) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  const auto field_of = [&](const nlohmann::json& body, int status) {
    auto r = c.post_json("/v1/studies", body);
    EXPECT_EQ(r.status, status) << body.dump() << " -> " << r.body;
    return r.json().value("field", std::string());
  };
  auto b = tiny_study({{"sigma_a_rel_err", 0.02}}, 100);
  b["point"]["protocol"] = "cosine";
  EXPECT_EQ(field_of(b, 400), "point.protocol");
  b = tiny_study({{"sigma_a_rel_err", 0.02}}, 100);
  b["point"]["phi"] = 5;
  EXPECT_EQ(field_of(b, 422), "point.phi");
  b = tiny_study({{"sigma_a_rel_err", 0.02}}, 100);
  b["point"]["shear_rate"] = 0.1;
  EXPECT_EQ(field_of(b, 422), "point.shear_rate");
  EXPECT_EQ(field_of(tiny_study({{"sigma_a_rel_err", 0}}, 100), 422), "target.sigma_a_rel_err");
  EXPECT_EQ(field_of(tiny_study({{"sigma_a_rel_err", 0.02}, {"sigma_a_abs_err", 1}}, 100), 422), "target");
  EXPECT_EQ(field_of(tiny_study({{"sigma_a_rel_err", 0.02}}, -1), 422), "budget.cpu_seconds");
  b = tiny_study({{"sigma_a_rel_err", 0.02}}, 100);
  b["design"]["shear_rates"] = {0.05, 20};
  EXPECT_EQ(field_of(b, 422), "design.shear_rates[1]");
  for (const nlohmann::json& bad : {nlohmann::json(-1), nlohmann::json(1.5), nlohmann::json(2e15),
                                    nlohmann::json(2000000000000000), nlohmann::json("1")}) {
    b = tiny_study({{"sigma_a_rel_err", 0.02}}, 100);
    b["design"]["first_seed"] = bad;
    EXPECT_EQ(field_of(b, 422), "design.first_seed") << bad;
  }
  b = tiny_study({{"sigma_a_rel_err", 0.02}}, 100);
  b["design"]["strategy"] = "best";
  EXPECT_EQ(field_of(b, 422), "design.strategy");
  b["design"]["strategy"] = "uniform";
  b["design"]["shear_rates"] = {0.05, 0.1};  // the uniform design cannot add the third rate the law's test needs
  EXPECT_EQ(field_of(b, 422), "design.shear_rates");
  b = tiny_study({{"sigma_a_rel_err", 0.02}}, 100);
  b["analysis"]["threshold"] = -1;
  EXPECT_EQ(field_of(b, 422), "analysis.threshold");
  EXPECT_EQ(c.get("/v1/studies").json()["studies"].size(), 0u);  // nothing stored
}
