// Which runs an analysis takes (docs/analysis.md, Which runs a fit takes), through a real daemon: a run that was
// extended is superseded by its continuation (counted once, in runs.superseded), the run filters choose
// among the runs of a point on every analysis route, only the most common set of protocol options is pooled
// unless mix_options, the missing counts are of the runs the filters select, and the export marks lineage.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "test_support.h"
#include "wetgran/analysis.h"

using namespace wgtest;
using namespace std::chrono_literals;

namespace {

nlohmann::json selection_sweep() {
  return {{"phi", {0.8}},     {"eps", {0.05}},        {"shear_rate", {0.05, 0.1, 0.2}}, {"L", 10},
          {"seeds", 3},       {"strain", 3},          {"strain_skip", 1},              {"snapshots", 9}};
}

const std::string kFitsAtPoint = "/v1/fits?phi=0.8&eps=0.05&L=10&bootstrap=0";

// The done sweep's id and its run ids.
std::pair<std::string, std::vector<std::string>> run_sweep(const Client& c, const nlohmann::json& request) {
  const auto sweep = c.post_json("/v1/sweeps", request).json();
  const std::string sid = sweep["id"];
  EXPECT_TRUE(wait_for([&] { return c.get("/v1/sweeps/" + sid).json()["finished"] == true; }, 120s));
  std::vector<std::string> ids;
  for (const auto& r : sweep["runs"]) ids.push_back(r["id"]);
  return {sid, ids};
}

// sigma_a of the fit of these runs computed in this process from their stored results (default options, but
// mix_options as given).
double sigma_a_of(const Client& c, const std::vector<std::string>& ids, bool mix_options) {
  std::vector<wetgran::analysis::RunDigest> digests;
  for (const auto& id : ids)
    digests.push_back(wetgran::analysis::digest_run(c.get("/v1/runs/" + id + "/result").json(), {}, id));
  wetgran::analysis::FitOptions opt;
  opt.bootstrap_replicas = 0;
  opt.mix_options = mix_options;
  return wetgran::analysis::fit_point(digests, opt).sigma_a;
}

}  // namespace

TEST(RunSelection, AnExtendedRunIsCountedOnceInTheFit) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  auto [sid, ids] = run_sweep(c, selection_sweep());
  ASSERT_EQ(ids.size(), 9u);
  const auto before = c.get(kFitsAtPoint).json();
  ASSERT_FALSE(before["sigma_a"].is_null()) << before.dump();
  ASSERT_EQ(before["runs"]["total"], 9);

  const std::string parent = ids[0];
  const auto ext = c.post_json("/v1/runs/" + parent + "/extend", {{"strain", 4}});
  ASSERT_EQ(ext.status, 201) << ext.body;
  const std::string child = ext.json()["id"];
  ASSERT_EQ(wait_state(c, child, {"done", "failed"})["state"], "done");

  // The child's strain and snapshot count are another set of protocol options: by default the fit takes the 8
  // runs of the sweep's set and names the child's set as left out; mix_options pools them.
  // (With the parent superseded and the child left out, a rate may keep too few runs: then the error says so.)
  const auto by_default = c.get(kFitsAtPoint).json();
  if (by_default["sigma_a"].is_null()) {
    EXPECT_NE(by_default.value("error", "").find("1 runs of 1 other sets of protocol options left out"),
              std::string::npos)
        << by_default.dump();
  } else {
    EXPECT_EQ(by_default["runs"]["total"], 8) << by_default["runs"].dump();
    EXPECT_EQ(by_default["runs"]["options"]["left_out"], 1);
    EXPECT_EQ(by_default["runs"]["options"]["other_sets"][0]["options"]["strain"], 4);
  }
  const auto fit = c.get(kFitsAtPoint + "&mix_options=true").json();
  ASSERT_FALSE(fit["sigma_a"].is_null()) << fit.dump();
  EXPECT_EQ(fit["runs"]["total"], 9) << "the child replaces its parent: " << fit["runs"].dump();
  EXPECT_EQ(fit["runs"]["superseded"], 1);
  EXPECT_EQ(fit["runs"]["options"]["mixed"], true);
  EXPECT_EQ(fit["runs_done"], 9);
  const auto run_ids = fit["run_ids"].get<std::vector<std::string>>();
  EXPECT_EQ(std::count(run_ids.begin(), run_ids.end(), parent), 0);
  EXPECT_EQ(std::count(run_ids.begin(), run_ids.end(), child), 1);
  std::vector<std::string> without_parent(ids.begin() + 1, ids.end());
  without_parent.push_back(child);
  const double expected = sigma_a_of(c, without_parent, true);
  EXPECT_NEAR(fit["sigma_a"].get<double>(), expected, 1e-12 * std::abs(expected));
}

TEST(RunSelection, TheRunFiltersChooseAmongTheRunsOfAPointOnEveryAnalysisRoute) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  auto [sid, ids] = run_sweep(c, selection_sweep());
  nlohmann::json other = selection_sweep();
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

  const auto sweep_only = c.get(kFitsAtPoint + "&sweep=" + sid);
  ASSERT_EQ(sweep_only.status, 200) << sweep_only.body;
  EXPECT_EQ(sweep_only.json()["runs_done"], 9);
  const auto strain2 = c.get(kFitsAtPoint + "&strain=2");
  ASSERT_EQ(strain2.status, 200) << strain2.body;
  EXPECT_EQ(strain2.json()["runs_done"], 1);
  const auto strain3 = c.get(kFitsAtPoint + "&strain=3&snapshots=9&integrator=gear5");
  ASSERT_EQ(strain3.status, 200) << strain3.body;
  EXPECT_EQ(strain3.json()["runs_done"], 9);
  EXPECT_EQ(c.get(kFitsAtPoint + "&study=none").status, 404) << "no run of the point is in that study";
  const auto bands = c.get("/v1/shear-bands?eps=0.05&L=10&strain=2");
  ASSERT_EQ(bands.status, 200) << bands.body;
  EXPECT_EQ(bands.json()["runs_done"], 1);
  EXPECT_EQ(c.get("/v1/critical-forces?eps=0.05&L=10&sweep=" + sid).status, 200);
  EXPECT_EQ(c.get("/v1/universality?strain=2").status, 200);
  const auto rows = c.get("/v1/export?eps=0.05&L=10&strain=2&per=run&format=jsonl");
  EXPECT_EQ(rows.status, 200) << rows.body;
  EXPECT_EQ(std::count(rows.body.begin(), rows.body.end(), '\n'), 1) << rows.body;
  // A value outside the table's range: 422 naming the field.
  const auto bad = c.get(kFitsAtPoint + "&strain=-1");
  EXPECT_EQ(bad.status, 422) << bad.body;
  EXPECT_EQ(bad.json()["field"], "strain");
}

namespace {

// A second sweep at the point of selection_sweep with other protocol options: strain 2, 5 snapshots, 2 seeds.
nlohmann::json other_options_sweep() {
  nlohmann::json other = selection_sweep();
  other["seeds"] = 2;
  other["strain"] = 2;
  other["snapshots"] = 5;
  return other;
}

bool has_warning(const nlohmann::json& doc, const std::string& text) {
  for (const auto& w : doc["warnings"])
    if (w.get<std::string>().find(text) != std::string::npos) return true;
  return false;
}

}  // namespace

TEST(RunSelection, ByDefaultAFitPoolsOnlyTheMostCommonSetOfProtocolOptions) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  auto [sid, ids] = run_sweep(c, selection_sweep());
  auto [other_sid, other_ids] = run_sweep(c, other_options_sweep());
  ASSERT_EQ(other_ids.size(), 6u);

  const auto fit = c.get(kFitsAtPoint).json();
  ASSERT_FALSE(fit["sigma_a"].is_null()) << fit.dump();
  const auto& options = fit["runs"]["options"];
  EXPECT_EQ(fit["runs"]["total"], 9) << fit["runs"].dump();
  EXPECT_EQ(options["mixed"], false);
  EXPECT_EQ(options["taken"]["strain"], 3);
  EXPECT_EQ(options["taken"]["snapshots"], 9);
  EXPECT_EQ(options["left_out"], 6);
  ASSERT_EQ(options["other_sets"].size(), 1u);
  EXPECT_EQ(options["other_sets"][0]["options"]["strain"], 2);
  EXPECT_EQ(options["other_sets"][0]["runs"], 6);
  EXPECT_TRUE(has_warning(fit, "6 runs of 1 other sets of protocol options left out")) << fit["warnings"].dump();
  EXPECT_NEAR(fit["sigma_a"].get<double>(), sigma_a_of(c, ids, false), 1e-12);

  // The other set chosen with the run filters, then every set pooled.
  const auto other = c.get(kFitsAtPoint + "&strain=2").json();
  EXPECT_EQ(other["runs_done"], 6) << other.dump();
  if (other.contains("runs")) {  // the 6 runs may be too few to fit: then there is no runs block
    EXPECT_EQ(other["runs"]["total"], 6);
    EXPECT_EQ(other["runs"]["options"]["taken"]["strain"], 2);
    EXPECT_EQ(other["runs"]["options"]["left_out"], 0);
  } else {
    EXPECT_EQ(other.value("error", "").find("other sets"), std::string::npos) << other.dump();
  }
  const auto mixed = c.get(kFitsAtPoint + "&mix_options=true").json();
  EXPECT_EQ(mixed["runs"]["total"], 15);
  EXPECT_EQ(mixed["runs"]["options"]["mixed"], true);
  EXPECT_TRUE(mixed["runs"]["options"]["taken"].is_null());
  EXPECT_TRUE(has_warning(mixed, "pooled into one fit, as mix_options asks")) << mixed["warnings"].dump();
  std::vector<std::string> all = ids;
  all.insert(all.end(), other_ids.begin(), other_ids.end());
  EXPECT_NEAR(mixed["sigma_a"].get<double>(), sigma_a_of(c, all, true), 1e-12);

  // The shear bands of the point: the same choice per point.
  const auto bands = c.get("/v1/shear-bands?eps=0.05&L=10").json();
  ASSERT_EQ(bands["points"].size(), 1u) << bands.dump();
  EXPECT_EQ(bands["points"][0]["runs"], 9);
  EXPECT_EQ(bands["points"][0]["options"]["left_out"], 6);
  const auto bands_mixed = c.get("/v1/shear-bands?eps=0.05&L=10&mix_options=true").json();
  EXPECT_EQ(bands_mixed["points"][0]["runs"], 15);
  EXPECT_EQ(bands_mixed["points"][0]["options"]["mixed"], true);
  const auto bad = c.get(kFitsAtPoint + "&mix_options=maybe");
  EXPECT_EQ(bad.status, 400) << bad.body;
  EXPECT_EQ(bad.json()["field"], "mix_options");
}

TEST(RunSelection, MissingCountsOnlyTheRunsTheFiltersSelect) {
  TempDir dir;
  std::string sid;
  {
    Daemon d(dir, {"--workers", "2"});
    d.start();
    sid = run_sweep(d.client(), selection_sweep()).first;
    d.terminate();
  }
  Daemon d(dir, {"--workers", "0"});  // the second sweep stays queued
  d.start();
  auto c = d.client();
  const auto queued = c.post_json("/v1/sweeps", other_options_sweep());
  ASSERT_EQ(queued.status, 202) << queued.body;
  const std::string queued_sid = queued.json()["id"];

  const auto all = c.get(kFitsAtPoint).json();
  EXPECT_EQ(all["missing"]["queued"], 6) << all["missing"].dump();
  EXPECT_EQ(all["complete"], false);
  for (const std::string& filter : {"&sweep=" + sid, std::string("&strain=3")}) {
    const auto selected = c.get(kFitsAtPoint + filter).json();
    EXPECT_EQ(selected["missing"]["total"], 0) << filter << ": " << selected["missing"].dump();
    EXPECT_EQ(selected["complete"], true) << filter;
  }
  const auto waiting = c.get(kFitsAtPoint + "&sweep=" + queued_sid).json();
  EXPECT_EQ(waiting["missing"]["queued"], 6) << waiting.dump();
  const auto bands = c.get("/v1/shear-bands?eps=0.05&L=10&strain=3").json();
  EXPECT_EQ(bands["complete"], true) << bands["missing"].dump();
  EXPECT_TRUE(bands["missing"].empty());
  const auto bands_all = c.get("/v1/shear-bands?eps=0.05&L=10").json();
  EXPECT_EQ(bands_all["complete"], false);
}

TEST(RunSelection, TheExportMarksTheRunsAContinuationSupersedes) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  auto [sid, ids] = run_sweep(c, selection_sweep());
  const auto ext = c.post_json("/v1/runs/" + ids[0] + "/extend", {{"strain", 4}});
  ASSERT_EQ(ext.status, 201) << ext.body;
  const std::string child = ext.json()["id"];
  ASSERT_EQ(wait_state(c, child, {"done", "failed"})["state"], "done");
  const auto rows = c.get("/v1/export?eps=0.05&L=10&per=run&format=jsonl");
  ASSERT_EQ(rows.status, 200) << rows.body;
  int lines = 0, superseded = 0;
  std::istringstream in(rows.body);
  for (std::string line; std::getline(in, line); ++lines) {
    const auto row = nlohmann::json::parse(line);
    if (row["run_id"] == ids[0]) {
      EXPECT_EQ(row["superseded_by"], child);
      EXPECT_TRUE(row["parent"].is_null());
      ++superseded;
    } else if (row["run_id"] == child) {
      EXPECT_EQ(row["parent"], ids[0]);
      EXPECT_TRUE(row["superseded_by"].is_null());
    } else {
      EXPECT_TRUE(row["superseded_by"].is_null()) << line;
    }
  }
  EXPECT_EQ(lines, 10);
  EXPECT_EQ(superseded, 1);
}
