// Which runs an analysis takes (docs/analysis.md, Which runs a fit takes), through a real daemon: a run that was
// extended is superseded by its continuation (counted once, in runs.superseded), and the run filters choose
// among the runs of a point on every analysis route.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "test_support.h"
#include "wetgran/analysis.h"

using namespace wgtest;
using namespace std::chrono_literals;

namespace {

nlohmann::json small_sweep() {
  return {{"phi", {0.8}},     {"eps", {0.05}},        {"shear_rate", {0.05, 0.1, 0.2}}, {"L", 10},
          {"seeds", 3},       {"strain", 3},          {"strain_skip", 1},              {"snapshots", 9}};
}

const std::string kPoint = "/v1/fits?phi=0.8&eps=0.05&L=10&bootstrap=0";

// The done sweep's id and its run ids.
std::pair<std::string, std::vector<std::string>> run_sweep(const Client& c, const nlohmann::json& request) {
  const auto sweep = c.post_json("/v1/sweeps", request).json();
  const std::string sid = sweep["id"];
  EXPECT_TRUE(wait_for([&] { return c.get("/v1/sweeps/" + sid).json()["finished"] == true; }, 120s));
  std::vector<std::string> ids;
  for (const auto& r : sweep["runs"]) ids.push_back(r["id"]);
  return {sid, ids};
}

// sigma_a of the fit of these runs computed in this process from their stored results (default options).
double sigma_a_of(const Client& c, const std::vector<std::string>& ids) {
  std::vector<wetgran::analysis::RunDigest> digests;
  for (const auto& id : ids)
    digests.push_back(wetgran::analysis::digest_run(c.get("/v1/runs/" + id + "/result").json(), {}, id));
  wetgran::analysis::FitOptions opt;
  opt.bootstrap_replicas = 0;
  return wetgran::analysis::fit_point(digests, opt).sigma_a;
}

}  // namespace

TEST(RunSelection, AnExtendedRunIsCountedOnceInTheFit) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  auto [sid, ids] = run_sweep(c, small_sweep());
  ASSERT_EQ(ids.size(), 9u);
  const auto before = c.get(kPoint).json();
  ASSERT_FALSE(before["sigma_a"].is_null()) << before.dump();
  ASSERT_EQ(before["runs"]["total"], 9);

  const std::string parent = ids[0];
  const auto ext = c.post_json("/v1/runs/" + parent + "/extend", {{"strain", 4}});
  ASSERT_EQ(ext.status, 201) << ext.body;
  const std::string child = ext.json()["id"];
  ASSERT_EQ(wait_state(c, child, {"done", "failed"})["state"], "done");

  const auto fit = c.get(kPoint).json();
  ASSERT_FALSE(fit["sigma_a"].is_null()) << fit.dump();
  EXPECT_EQ(fit["runs"]["total"], 9) << "the child replaces its parent: " << fit["runs"].dump();
  EXPECT_EQ(fit["runs"]["superseded"], 1);
  EXPECT_EQ(fit["runs_done"], 9);
  const auto run_ids = fit["run_ids"].get<std::vector<std::string>>();
  EXPECT_EQ(std::count(run_ids.begin(), run_ids.end(), parent), 0);
  EXPECT_EQ(std::count(run_ids.begin(), run_ids.end(), child), 1);
  std::vector<std::string> without_parent(ids.begin() + 1, ids.end());
  without_parent.push_back(child);
  const double expected = sigma_a_of(c, without_parent);
  EXPECT_NEAR(fit["sigma_a"].get<double>(), expected, 1e-12 * std::abs(expected));
}

TEST(RunSelection, TheRunFiltersChooseAmongTheRunsOfAPointOnEveryAnalysisRoute) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  auto [sid, ids] = run_sweep(c, small_sweep());
  nlohmann::json other = small_sweep();
  other["shear_rate"] = 0.1;
  other["phi"] = 0.8;
  other["eps"] = 0.05;
  other["seed"] = 7;
  other.erase("seeds");
  other["strain"] = 2;
  other["snapshots"] = 5;
  const auto posted = c.post_json("/v1/runs", other);
  ASSERT_EQ(posted.status, 202) << posted.body;
  ASSERT_EQ(wait_state(c, posted.json()["id"], {"done", "failed"})["state"], "done");

  const auto sweep_only = c.get(kPoint + "&sweep=" + sid);
  ASSERT_EQ(sweep_only.status, 200) << sweep_only.body;
  EXPECT_EQ(sweep_only.json()["runs_done"], 9);
  const auto strain2 = c.get(kPoint + "&strain=2");
  ASSERT_EQ(strain2.status, 200) << strain2.body;
  EXPECT_EQ(strain2.json()["runs_done"], 1);
  const auto strain3 = c.get(kPoint + "&strain=3&snapshots=9&integrator=gear5");
  ASSERT_EQ(strain3.status, 200) << strain3.body;
  EXPECT_EQ(strain3.json()["runs_done"], 9);
  EXPECT_EQ(c.get(kPoint + "&study=none").status, 404) << "no run of the point is in that study";
  const auto bands = c.get("/v1/shear-bands?eps=0.05&L=10&strain=2");
  ASSERT_EQ(bands.status, 200) << bands.body;
  EXPECT_EQ(bands.json()["runs_done"], 1);
  EXPECT_EQ(c.get("/v1/critical-forces?eps=0.05&L=10&sweep=" + sid).status, 200);
  EXPECT_EQ(c.get("/v1/universality?strain=2").status, 200);
  const auto rows = c.get("/v1/export?eps=0.05&L=10&strain=2&per=run&format=jsonl");
  EXPECT_EQ(rows.status, 200) << rows.body;
  EXPECT_EQ(std::count(rows.body.begin(), rows.body.end(), '\n'), 1) << rows.body;
  // A value outside the table's range: 422 naming the field.
  const auto bad = c.get(kPoint + "&strain=-1");
  EXPECT_EQ(bad.status, 422) << bad.body;
  EXPECT_EQ(bad.json()["field"], "strain");
}
