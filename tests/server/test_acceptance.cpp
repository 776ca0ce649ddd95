// GET /v1/runs/{id}/acceptance through a real daemon: the per-snapshot verdicts under every filter
// option equal what the analysis library computes for the stored result, and add up to the counts of
// /v1/shear-bands; bad options and runs that cannot be judged get problems naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "test_support.h"
#include "wetgran/analysis.h"

using namespace wgtest;
namespace wa = wetgran::analysis;

namespace {

// The profile a snapshot is judged by, read from the result document directly.
std::vector<double> profile_of(const nlohmann::json& snapshot, bool window) {
  return (window ? snapshot["window"]["v_y"] : snapshot["stripes"]["v_y"]).get<std::vector<double>>();
}

struct Options {
  std::string query;  // as the client sends it
  wa::FilterOptions filter;
};

std::vector<Options> all_options() {
  std::vector<Options> out;
  for (auto mode : {wa::FilterMode::Local, wa::FilterMode::Amplitude})
    for (bool window : {false, true})
      for (double threshold : {0.3, 0.5, 4.0}) {
        wa::FilterOptions f;
        f.mode = mode;
        f.use_window = window;
        f.threshold = threshold;
        char buf[96];
        std::snprintf(buf, sizeof buf, "filter=%s&window=%s&threshold=%g", wa::to_string(mode).c_str(),
                      window ? "true" : "false", threshold);
        out.push_back({buf, f});
      }
  return out;
}

// Asserts that the acceptance document `a` is the library's verdict on `result` under `f`.
void expect_library_verdicts(const nlohmann::json& a, const nlohmann::json& result, const wa::FilterOptions& f) {
  const double gd = result["params"]["shear_rate"], L = result["params"]["L"];
  EXPECT_EQ(a["filter"]["mode"], wa::to_string(f.mode));
  EXPECT_EQ(a["filter"]["threshold"], f.threshold);
  EXPECT_EQ(a["filter"]["window"], f.use_window);
  EXPECT_EQ(a["params"], result["params"]);
  EXPECT_EQ(a["N"], result["N"]);
  for (int k = 0; k < 10; ++k) {
    EXPECT_DOUBLE_EQ(a["stripes"]["x"][k].get<double>(), (k + 0.5) * L / 10) << k;
    EXPECT_DOUBLE_EQ(a["stripes"]["ideal_v_y"][k].get<double>(), wa::ideal_stripe_velocity(k, gd, L)) << k;
  }
  const auto& snaps = result["snapshots"];
  ASSERT_EQ(a["snapshots"].size(), snaps.size());
  int accepted = 0, rejected = 0, skipped = 0;
  for (std::size_t i = 0; i < snaps.size(); ++i) {
    SCOPED_TRACE("snapshot " + std::to_string(i));
    const auto& v = a["snapshots"][i];
    EXPECT_EQ(v["index"], i);
    EXPECT_EQ(v["strain"], snaps[i]["strain"]);
    // The first snapshot has no window and an empty window is not judged (docs/result-format.md).
    if (f.use_window && (!snaps[i].contains("window") || snaps[i]["window"]["steps"] == 0)) {
      EXPECT_EQ(v["judged"], false);
      EXPECT_TRUE(v["accepted"].is_null());
      ++skipped;
      continue;
    }
    ASSERT_EQ(v["judged"], true);
    const auto vy = profile_of(snaps[i], f.use_window);
    EXPECT_EQ(v["v_y"].get<std::vector<double>>(), vy);
    const double dev = wa::profile_deviation(vy, gd, L, f.mode);
    if (std::isfinite(dev))
      EXPECT_EQ(v["max_deviation"].get<double>(), dev);
    else
      EXPECT_TRUE(v["max_deviation"].is_null());
    EXPECT_EQ(v["accepted"], dev <= f.threshold);
    for (int k = 0; k < 10; ++k) {
      const double w = wa::ideal_stripe_velocity(k, gd, L);
      const double scale = f.mode == wa::FilterMode::Local ? std::abs(w) : std::abs(gd) * L / 2;
      EXPECT_DOUBLE_EQ(v["deviation"][k].get<double>(), (vy[static_cast<std::size_t>(k)] - w) / scale) << k;
    }
    (dev <= f.threshold ? accepted : rejected)++;
  }
  EXPECT_EQ(a["accepted"], accepted);
  EXPECT_EQ(a["rejected"], rejected);
  EXPECT_EQ(a["skipped"], skipped);
  EXPECT_EQ(a["total"], accepted + rejected);
  // ... and the counts the fits and shear bands are made from
  const auto digest = wa::digest_run(result, f, a["id"]);
  EXPECT_EQ(a["accepted"], digest.accepted);
  EXPECT_EQ(a["rejected"], digest.rejected);
}

}  // namespace

TEST(Acceptance, VerdictsAreTheAnalysisLibrarysUnderEveryFilterOption) {
  TempDir dir;
  Daemon d(dir);
  d.start();
  auto c = d.client();
  std::vector<std::string> ids;
  for (int seed : {1, 2}) {  // tiny_run gives phi, eps and shear_rate explicitly
    auto r = c.post_json("/v1/runs", tiny_run(seed, 1.0, 0.05));
    ASSERT_EQ(r.status, 202) << r.body;
    ids.push_back(r.json()["id"]);
  }
  for (const auto& id : ids) ASSERT_EQ(wait_state(c, id, {"done", "failed"})["state"], "done");

  int accepted_somewhere = 0, rejected_somewhere = 0;
  for (const auto& id : ids) {
    auto res = c.get("/v1/runs/" + id + "/result");
    ASSERT_EQ(res.status, 200);
    const auto result = res.json();
    for (const auto& o : all_options()) {
      SCOPED_TRACE(id + "?" + o.query);
      auto r = c.get("/v1/runs/" + id + "/acceptance?" + o.query);
      ASSERT_EQ(r.status, 200) << r.body;
      const auto a = r.json();
      EXPECT_EQ(a["id"], id);
      expect_library_verdicts(a, result, o.filter);
      accepted_somewhere += a["accepted"].get<int>();
      rejected_somewhere += a["rejected"].get<int>();
    }
    // No options: the analysis library's defaults, as /v1/fits and /v1/shear-bands take them.
    auto r = c.get("/v1/runs/" + id + "/acceptance");
    ASSERT_EQ(r.status, 200) << r.body;
    expect_library_verdicts(r.json(), result, wa::FilterOptions{});
  }
  // The options choose between verdicts: both kinds occur, or the comparisons above prove little.
  EXPECT_GT(accepted_somewhere, 0);
  EXPECT_GT(rejected_somewhere, 0);

  // Summed over the runs of a shear rate, the verdicts are the shear-band counts of that rate.
  for (const char* q : {"", "filter=local", "filter=amplitude&window=true", "filter=local&threshold=4"}) {
    SCOPED_TRACE(q);
    auto bands = c.get(std::string("/v1/shear-bands?eps=0.05&L=8&phi=0.7&") + q);
    ASSERT_EQ(bands.status, 200) << bands.body;
    const auto rate = bands.json()["points"][0]["by_shear_rate"][0];
    ASSERT_EQ(rate["shear_rate"], 0.05);
    int acc = 0, rej = 0;
    for (const auto& id : ids) {
      const auto a = c.get("/v1/runs/" + id + "/acceptance?" + q).json();
      acc += a["accepted"].get<int>();
      rej += a["rejected"].get<int>();
    }
    EXPECT_EQ(rate["accepted"], acc);
    EXPECT_EQ(rate["rejected"], rej);
  }
  EXPECT_EQ(d.terminate(), 0);
}

TEST(Acceptance, BadOptionsAndRunsThatCannotBeJudgedNameTheField) {
  TempDir dir;
  Daemon d(dir);
  d.start();
  auto c = d.client();
  auto no_window = tiny_run(3);
  no_window["window"] = false;
  auto no_profiles = tiny_run(4);
  no_profiles["profiles"] = false;
  no_profiles["window"] = false;
  const std::string id = c.post_json("/v1/runs", tiny_run(5)).json()["id"];
  const std::string id_nw = c.post_json("/v1/runs", no_window).json()["id"];
  const std::string id_np = c.post_json("/v1/runs", no_profiles).json()["id"];
  for (const auto& i : {id, id_nw, id_np}) ASSERT_EQ(wait_state(c, i, {"done", "failed"})["state"], "done");

  struct Case {
    std::string target;
    int status;
    std::string field;
  };
  const std::string base = "/v1/runs/" + id + "/acceptance";
  const std::vector<Case> cases = {
      {base + "?filter=median", 422, "filter"},
      {base + "?filter=", 422, "filter"},
      {base + "?threshold=-1", 422, "threshold"},
      {base + "?threshold=0", 422, "threshold"},
      {base + "?threshold=1e999", 422, "threshold"},
      {base + "?threshold=abc", 400, "threshold"},
      {base + "?window=maybe", 400, "window"},
      {base + "?filter=local&filter=amplitude", 400, "filter"},
      {base + "?phi=0.7", 400, "phi"},
      {"/v1/runs/0123456789abcdef/acceptance", 404, "id"},
      {"/v1/runs/not-an-id/acceptance", 404, "id"},
      {"/v1/runs/" + id_nw + "/acceptance?window=true", 422, "window"},
      {"/v1/runs/" + id_np + "/acceptance", 422, "id"},
  };
  for (const auto& tc : cases) {
    SCOPED_TRACE(tc.target);
    auto r = c.get(tc.target);
    EXPECT_EQ(r.status, tc.status) << r.body;
    EXPECT_EQ(r.header("content-type"), "application/problem+json");
    const auto p = nlohmann::json::parse(r.body, nullptr, false);
    ASSERT_TRUE(p.is_object()) << r.body;
    EXPECT_EQ(p["field"], tc.field) << r.body;
    EXPECT_TRUE(p["allowed"].is_string()) << r.body;
  }
  // The run without window averages is judged on its instantaneous profiles.
  EXPECT_EQ(c.get("/v1/runs/" + id_nw + "/acceptance?window=false").status, 200);
  EXPECT_EQ(d.terminate(), 0);
}

TEST(Acceptance, ARunWithoutResultIsAConflict) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", tiny_run()).json()["id"];
  auto r = c.get("/v1/runs/" + id + "/acceptance?filter=local");
  EXPECT_EQ(r.status, 409) << r.body;
  EXPECT_EQ(r.json()["field"], "state");
  EXPECT_EQ(d.terminate(), 0);
}

// A run of more snapshots than the daemon decodes at a time (kSnapshotBatch): the verdicts across the
// batches' seams are the library's on the whole result, the body is the JSON library's own text of it, and
// the export's rows carry the same verdicts.
TEST(Acceptance, ARunOfManyBatchesOfSnapshotsIsJudgedWhole) {
  TempDir dir;
  Daemon d(dir);
  d.start();
  auto c = d.client();
  auto run = tiny_run(3, 1.0, 0.05);
  run["snapshots"] = 600;
  run["strain_skip"] = 0;
  auto r = c.post_json("/v1/runs", run);
  ASSERT_EQ(r.status, 202) << r.body;
  const std::string id = r.json()["id"];
  ASSERT_EQ(wait_state(c, id, {"done", "failed"})["state"], "done");
  const auto result = c.get("/v1/runs/" + id + "/result").json();
  ASSERT_EQ(result["snapshots"].size(), 600u);
  for (const auto& o : all_options()) {
    SCOPED_TRACE(o.query);
    auto a = c.get("/v1/runs/" + id + "/acceptance?" + o.query);
    ASSERT_EQ(a.status, 200) << a.body;
    EXPECT_EQ(a.body, a.json().dump());
    expect_library_verdicts(a.json(), result, o.filter);
  }
  auto rows = c.get("/v1/export?format=jsonl&per=snapshot");
  ASSERT_EQ(rows.status, 200) << rows.body;
  const auto verdicts = wa::snapshot_verdicts(result, wa::FilterOptions{});
  std::size_t n = 0, at = 0;
  for (std::size_t end; (end = rows.body.find('\n', at)) != std::string::npos; at = end + 1, ++n) {
    const auto row = nlohmann::json::parse(rows.body.substr(at, end - at));
    ASSERT_EQ(row["snapshot"], n);
    EXPECT_EQ(row["accepted"], verdicts[n].judged ? nlohmann::json(verdicts[n].accepted) : nlohmann::json());
  }
  EXPECT_EQ(n, 600u);
  EXPECT_EQ(d.terminate(), 0);
}
