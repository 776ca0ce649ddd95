// Sweeps through a real daemon: a small grid to completion, its fit and shear-band document, reuse of
// existing runs and of the sweep itself, Idempotency-Key replays, cancel and retry of the whole sweep.
#include <gtest/gtest.h>

#include <set>

#include "wetgran/run/run_spec.h"
#include "test_support.h"

using namespace wgtest;
using namespace std::chrono_literals;

namespace {

nlohmann::json small_sweep() {
  return {{"phi", {0.8}},     {"eps", {0.05}},        {"shear_rate", {0.05, 0.1, 0.2}}, {"L", 10},
          {"seeds", 2},       {"strain", 3},          {"strain_skip", 1},              {"snapshots", 10}};
}

}  // namespace

TEST(Sweeps, SmallSweepToCompletionAndItsFit) {
  TempDir dir;
  Daemon d(dir);
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/sweeps", small_sweep());
  ASSERT_EQ(r.status, 202) << r.body;
  auto sweep = r.json();
  const std::string sid = sweep["id"];
  EXPECT_EQ(r.header("location"), "/v1/sweeps/" + sid);
  ASSERT_EQ(sweep["runs"].size(), 6u);
  EXPECT_EQ(sweep["created_runs"], 6);
  std::set<std::pair<double, int>> grid;
  for (const auto& run : sweep["runs"]) {
    grid.insert({run["params"]["shear_rate"].get<double>(), run["params"]["seed"].get<int>()});
    EXPECT_EQ(run["params"]["L"], 10.0);
    EXPECT_EQ(run["sweeps"], nlohmann::json::array({sid}));
  }
  EXPECT_EQ(grid.size(), 6u);  // 3 shear rates x seeds 1..2

  // While runs are pending, the fit says how many are missing.
  auto early = c.get("/v1/fits?phi=0.8&eps=0.05&L=10");
  ASSERT_EQ(early.status, 200) << early.body;
  EXPECT_TRUE(early.json().contains("missing"));

  ASSERT_TRUE(wait_for([&] { return c.get("/v1/sweeps/" + sid).json()["finished"] == true; }, 90s));
  auto s = c.get("/v1/sweeps/" + sid).json();
  EXPECT_EQ(s["total"], 6);
  EXPECT_EQ(s["counts"]["done"].get<int>() + s["counts"]["failed"].get<int>(), 6);
  EXPECT_GT(s["counts"]["done"].get<int>(), 0);
  EXPECT_DOUBLE_EQ(s["progress"].get<double>(), 1.0);

  for (const std::string q : {"", "&filter=amplitude&window=true", "&filter=local&window=false&threshold=0.5"}) {
    auto f = c.get("/v1/fits?phi=0.8&eps=0.05&L=10" + q);
    ASSERT_EQ(f.status, 200) << q << " " << f.body;
    auto fit = f.json();
    EXPECT_TRUE(fit.contains("sigma_a")) << q;  // the fit may fail on noise: then sigma_a is null with an error
    EXPECT_TRUE(fit.contains("components")) << q;
    EXPECT_EQ(fit["missing"]["total"], 0);
    EXPECT_EQ(fit["complete"], true);
    EXPECT_EQ(fit["runs_done"], s["counts"]["done"]);
    // Provenance of the fit: the daemon's build and when the (cached) fit was computed.
    EXPECT_EQ(fit["provenance"]["engine_version"], wetgran::kEngineVersion) << q;
    EXPECT_TRUE(fit["provenance"].contains("computed_at")) << q;
    if (!fit["sigma_a"].is_null()) {
      EXPECT_EQ(fit["engine_versions"], nlohmann::json::array({wetgran::kEngineVersion}));
    }
  }
  // Every phi at (eps, L): the list for the collapse plot.
  auto all = c.get("/v1/fits?eps=0.05&L=10").json();
  ASSERT_EQ(all["fits"].size(), 1u);
  EXPECT_EQ(all["fits"][0]["phi"], 0.8);

  auto bands = c.get("/v1/shear-bands?eps=0.05&L=10");
  ASSERT_EQ(bands.status, 200) << bands.body;
  EXPECT_TRUE(bands.json().contains("points"));
  EXPECT_EQ(bands.json()["complete"], true);

  // A second, overlapping sweep reuses the six runs and adds three.
  auto more = small_sweep();
  more["seeds"] = {1, 2, 3};
  auto r2 = c.post_json("/v1/sweeps", more);
  ASSERT_EQ(r2.status, 202);
  EXPECT_EQ(r2.json()["created_runs"], 3);
  EXPECT_EQ(r2.json()["deduplicated_runs"], 6);
  EXPECT_EQ(c.get("/v1/runs?limit=1000").json()["runs"].size(), 9u);
  auto list = c.get("/v1/sweeps").json();
  EXPECT_EQ(list["sweeps"].size(), 2u);
  EXPECT_EQ(c.get("/v1/runs?sweep=" + r2.json()["id"].get<std::string>()).json()["runs"].size(), 9u);
  EXPECT_EQ(d.terminate(), 0);
}

TEST(Sweeps, IdempotencyKeyMakesRetriesSafe) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  auto body = small_sweep();
  auto a = c.post_json("/v1/sweeps", body, {{"Idempotency-Key", "key-1"}});
  ASSERT_EQ(a.status, 202);
  auto b = c.post_json("/v1/sweeps", body, {{"Idempotency-Key", "key-1"}});
  ASSERT_EQ(b.status, 202);
  EXPECT_EQ(b.header("idempotent-replayed"), "true");
  EXPECT_EQ(b.json()["id"], a.json()["id"]);
  EXPECT_EQ(b.json()["runs"].size(), 6u);
  EXPECT_EQ(c.get("/v1/sweeps").json()["sweeps"].size(), 1u);
  // The same key with another body is refused.
  body["seeds"] = 3;
  auto e = c.post_json("/v1/sweeps", body, {{"Idempotency-Key", "key-1"}});
  EXPECT_EQ(e.status, 422);
  EXPECT_EQ(e.json()["field"], "Idempotency-Key");
  // Without a key, the same body again is the same sweep, its runs submitted again.
  auto f = c.post_json("/v1/sweeps", small_sweep());
  EXPECT_EQ(f.status, 202);
  EXPECT_EQ(f.json()["id"], a.json()["id"]);
  EXPECT_EQ(f.json()["reused_sweep"], true);
  EXPECT_EQ(f.json()["deduplicated_runs"], 6);
  EXPECT_EQ(c.get("/v1/sweeps").json()["sweeps"].size(), 1u);
  EXPECT_EQ(c.get("/v1/runs").json()["runs"].size(), 6u);
}

TEST(Sweeps, CancelAndRetryTheWholeSweep) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});  // nothing runs: the runs stay queued until cancelled
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/sweeps", small_sweep());
  ASSERT_EQ(r.status, 202) << r.body;
  const std::string sid = r.json()["id"];
  // One run of the sweep cancelled on its own first: the sweep's cancel leaves it as it is.
  const std::string first = r.json()["runs"][0]["id"];
  ASSERT_EQ(c.del("/v1/runs/" + first).status, 200);

  auto cancel = c.del("/v1/sweeps/" + sid);
  ASSERT_EQ(cancel.status, 200) << cancel.body;
  EXPECT_EQ(cancel.json()["action"], "cancel");
  EXPECT_EQ(cancel.json()["changed"], 5);
  EXPECT_EQ(cancel.json()["unchanged"], 1);
  EXPECT_EQ(cancel.json()["runs"].size(), 5u);
  auto s = c.get("/v1/sweeps/" + sid + "?runs=false").json();
  EXPECT_EQ(s["counts"]["cancelled"], 6);
  EXPECT_EQ(s["counts"]["queued"], 0);
  // Nothing left to cancel: 200 with no change.
  EXPECT_EQ(c.del("/v1/sweeps/" + sid).json()["changed"], 0);

  auto retry = c.post_json("/v1/sweeps/" + sid + "/retry", nlohmann::json::object());
  ASSERT_EQ(retry.status, 202) << retry.body;
  EXPECT_EQ(retry.header("location"), "/v1/sweeps/" + sid);
  EXPECT_EQ(retry.json()["action"], "retry");
  EXPECT_EQ(retry.json()["changed"], 6);
  EXPECT_EQ(retry.json()["unchanged"], 0);
  s = c.get("/v1/sweeps/" + sid + "?runs=false").json();
  EXPECT_EQ(s["counts"]["queued"], 6);
  EXPECT_EQ(s["counts"]["cancelled"], 0);
  EXPECT_EQ(c.post_json("/v1/sweeps/" + sid + "/retry", nlohmann::json::object()).json()["changed"], 0);

  EXPECT_EQ(c.del("/v1/sweeps/s999999").status, 404);
  EXPECT_EQ(c.post_json("/v1/sweeps/s999999/retry", nlohmann::json::object()).status, 404);
}

TEST(Sweeps, TheSameRequestAgainReusesTheSweepAndQueuesItsCancelledRuns) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  auto first = c.post_json("/v1/sweeps", small_sweep());
  ASSERT_EQ(first.status, 202) << first.body;
  const std::string sid = first.json()["id"];
  EXPECT_EQ(first.json()["reused_sweep"], false);
  ASSERT_EQ(c.del("/v1/sweeps/" + sid).json()["changed"], 6);

  auto again = c.post_json("/v1/sweeps", small_sweep());
  ASSERT_EQ(again.status, 202) << again.body;
  EXPECT_EQ(again.json()["id"], sid);
  EXPECT_EQ(again.json()["reused_sweep"], true);
  EXPECT_EQ(again.json()["created_runs"], 0);
  EXPECT_EQ(again.json()["deduplicated_runs"], 6);
  const auto again_doc = again.json();
  for (const auto& r : again_doc["runs"]) {
    EXPECT_EQ(r["state"], "queued");
    EXPECT_EQ(r["sweeps"], nlohmann::json::array({sid}));  // listed once
  }
  EXPECT_EQ(c.get("/v1/sweeps?limit=10").json()["sweeps"].size(), 1u);
  EXPECT_EQ(c.get("/v1/sweeps/" + sid + "?runs=false").json()["counts"]["queued"], 6);

  // Another request (one more seed) is another sweep; its runs include the first sweep's.
  auto other_body = small_sweep();
  other_body["seeds"] = 3;
  auto other = c.post_json("/v1/sweeps", other_body);
  ASSERT_EQ(other.status, 202) << other.body;
  EXPECT_NE(other.json()["id"], sid);
  EXPECT_EQ(other.json()["reused_sweep"], false);
  EXPECT_EQ(other.json()["created_runs"], 3);
}
