// Studies through a real daemon on tiny runs: a loose target that is met, a tiny budget that is spent, a
// restart in the middle, cancel (keeping the runs a sweep shares), and the request's errors.
#include <gtest/gtest.h>

#include "test_support.h"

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

TEST(Studies, TinyBudgetEndsSpent) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/studies", tiny_study({{"sigma_a_rel_err", 1e-4}}, 0.001));
  ASSERT_EQ(r.status, 202) << r.body;
  const auto s = wait_finished(c, r.json()["id"]);
  EXPECT_EQ(s["state"], "budget_spent") << s.dump(1);
  EXPECT_EQ(s["reason"].get<std::string>().rfind("the CPU budget is spent", 0), 0u) << s["reason"];
  EXPECT_EQ(s["runs"].size(), 9u);  // the starting design only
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
  b = tiny_study({{"sigma_a_rel_err", 0.02}}, 100);
  b["analysis"]["threshold"] = -1;
  EXPECT_EQ(field_of(b, 422), "analysis.threshold");
  EXPECT_EQ(c.get("/v1/studies").json()["studies"].size(), 0u);  // nothing stored
}
