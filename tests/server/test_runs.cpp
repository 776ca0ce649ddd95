// Runs through a real daemon: submit -> poll -> result and frame; deduplication; cancellation of
// queued and running runs; resubmission; retry of failed runs; listing with keyset pagination.
#include <gtest/gtest.h>

#include <set>

#include "wetgran/support/gzip.h"
#include "test_support.h"

using namespace wgtest;
using namespace std::chrono_literals;

TEST(Runs, SubmitPollFetchResultAndFrame) {
  TempDir dir;
  Daemon d(dir);
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/runs", tiny_run());
  ASSERT_EQ(r.status, 202) << r.body;
  auto rec = r.json();
  const std::string id = rec["id"];
  EXPECT_EQ(r.header("location"), "/v1/runs/" + id);
  EXPECT_EQ(rec["deduplicated"], false);
  EXPECT_EQ(rec["params"]["integrator"], "gear5");  // defaults echoed
  EXPECT_EQ(rec["params"]["strain"], 1.0);
  EXPECT_EQ(rec["params"]["dt"], "auto");
  for (const char* k : {"id", "state", "progress", "eta_seconds", "params", "priority", "created_at", "started_at",
                        "finished_at", "cpu_seconds", "wall_seconds", "error", "sweeps"})
    EXPECT_TRUE(rec.contains(k)) << k;

  auto done = wait_state(c, id, {"done", "failed"});
  ASSERT_EQ(done["state"], "done") << done.dump();
  EXPECT_EQ(done["progress"], 1.0);
  EXPECT_GT(done["cpu_seconds"].get<double>(), 0.0);
  EXPECT_GT(done["wall_seconds"].get<double>(), 0.0);
  EXPECT_TRUE(done["started_at"].is_string());
  EXPECT_TRUE(done["finished_at"].is_string());

  auto res = c.get("/v1/runs/" + id + "/result");
  ASSERT_EQ(res.status, 200);
  auto result = res.json();
  EXPECT_EQ(result["status"], "ok");
  EXPECT_EQ(result["snapshots"].size(), 5u);
  EXPECT_TRUE(result.contains("summary"));
  EXPECT_EQ(result["params"], done["params"]);
  EXPECT_FALSE(result.contains("frame"));  // served at /frame

  auto gz = c.request("GET", "/v1/runs/" + id + "/result", {}, {{"Accept-Encoding", "gzip"}});
  ASSERT_EQ(gz.status, 200);
  EXPECT_EQ(gz.header("content-encoding"), "gzip");  // stored gzip bodies are sent as they are
  EXPECT_LT(gz.body.size(), res.body.size());

  auto fr = c.get("/v1/runs/" + id + "/frame");
  ASSERT_EQ(fr.status, 200);
  auto frame = fr.json();
  EXPECT_EQ(frame["x"].size(), result["N"].get<std::size_t>());
  EXPECT_EQ(frame["r"].size(), frame["x"].size());
  EXPECT_TRUE(frame.contains("bridges"));
  EXPECT_TRUE(frame.contains("forces"));
  EXPECT_EQ(d.terminate(), 0);
}

TEST(Runs, IdenticalSubmissionIsDeduplicated) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  auto a = c.post_json("/v1/runs", tiny_run(7));
  ASSERT_EQ(a.status, 202);
  // Same parameters written differently (defaults spelled out, other priority): the same run.
  auto spec = tiny_run(7);
  spec["C"] = 1e4;
  spec["integrator"] = "gear5";
  spec["priority"] = 5;
  auto b = c.post_json("/v1/runs", spec);
  ASSERT_EQ(b.status, 200) << b.body;
  EXPECT_EQ(b.json()["deduplicated"], true);
  EXPECT_EQ(b.json()["id"], a.json()["id"]);
  EXPECT_EQ(b.header("location"), a.header("location"));
  auto other = c.post_json("/v1/runs", tiny_run(8));
  EXPECT_EQ(other.status, 202);
  EXPECT_NE(other.json()["id"], a.json()["id"]);
  auto list = c.get("/v1/runs").json();
  EXPECT_EQ(list["runs"].size(), 2u);
}

TEST(Runs, CancelQueuedAndRunningThenResubmit) {
  TempDir dir;
  Daemon d(dir, {"--workers", "1"});
  d.start();
  auto c = d.client();
  const std::string long_id = c.post_json("/v1/runs", tiny_run(1, 5000)).json()["id"];
  const std::string queued_id = c.post_json("/v1/runs", tiny_run(2, 5000)).json()["id"];
  auto running = wait_state(c, long_id, {"running"});
  ASSERT_EQ(running["state"], "running");
  // progress and ETA appear while it runs
  ASSERT_TRUE(wait_for([&] { return c.get("/v1/runs/" + long_id).json()["progress"].get<double>() > 0; }, 20s));
  EXPECT_TRUE(c.get("/v1/runs/" + long_id).json()["eta_seconds"].is_number());
  EXPECT_EQ(c.get("/v1/runs/" + queued_id).json()["state"], "queued");

  auto cq = c.del("/v1/runs/" + queued_id);
  ASSERT_EQ(cq.status, 200) << cq.body;
  EXPECT_EQ(cq.json()["state"], "cancelled");
  auto cr = c.del("/v1/runs/" + long_id);
  ASSERT_EQ(cr.status, 200) << cr.body;
  EXPECT_EQ(cr.json()["state"], "cancelled");
  // Cancelling again conflicts; the runs stay cancelled (the engine stopped, nothing was stored).
  auto again = c.del("/v1/runs/" + long_id);
  EXPECT_EQ(again.status, 409);
  EXPECT_EQ(again.json()["field"], "state");
  ASSERT_TRUE(wait_for([&] { return c.get("/v1/health").json()["running"] == 0; }, 20s));
  EXPECT_EQ(c.get("/v1/runs/" + long_id).json()["state"], "cancelled");
  EXPECT_EQ(c.get("/v1/runs/" + queued_id).json()["state"], "cancelled");
  EXPECT_EQ(c.get("/v1/runs/" + long_id + "/result").status, 409);

  // Submitting the same parameters again queues the cancelled run again (same id).
  auto re = c.post_json("/v1/runs", tiny_run(2, 5000));
  ASSERT_EQ(re.status, 202) << re.body;
  EXPECT_EQ(re.json()["id"], queued_id);
  EXPECT_EQ(re.json()["requeued"], true);
  EXPECT_EQ(wait_state(c, queued_id, {"running"})["state"], "running");
  EXPECT_EQ(c.del("/v1/runs/" + queued_id).status, 200);
  EXPECT_EQ(c.get("/v1/runs?state=cancelled").json()["runs"].size(), 2u);
  EXPECT_EQ(d.terminate(), 0);
}

TEST(Runs, FailedRunKeepsReasonAndCanBeRetried) {
  TempDir dir;
  Daemon d(dir, {"--workers", "1"});
  d.start();
  auto c = d.client();
  auto spec = tiny_run(3);
  spec["dt"] = 0.05;  // accepted (above 0.5 steps per collision), but unstable: the overlap guard stops the run
  const std::string id = c.post_json("/v1/runs", spec).json()["id"];
  auto rec = wait_state(c, id, {"done", "failed"});
  ASSERT_EQ(rec["state"], "failed") << rec.dump();
  EXPECT_TRUE(rec["error"].is_string());
  EXPECT_FALSE(rec["error"].get<std::string>().empty());
  EXPECT_EQ(c.get("/v1/runs/" + id + "/result").status, 409);
  // An identical submission returns the failed run; retry queues it again.
  auto dup = c.post_json("/v1/runs", spec);
  EXPECT_EQ(dup.status, 200);
  EXPECT_EQ(dup.json()["state"], "failed");
  auto retry = c.request("POST", "/v1/runs/" + id + "/retry");
  ASSERT_EQ(retry.status, 202) << retry.body;
  EXPECT_EQ(retry.json()["state"], "queued");
  EXPECT_EQ(wait_state(c, id, {"failed"})["state"], "failed");
  // A done run cannot be retried.
  const std::string ok_id = c.post_json("/v1/runs", tiny_run(4)).json()["id"];
  ASSERT_EQ(wait_state(c, ok_id, {"done", "failed"})["state"], "done");
  auto r2 = c.request("POST", "/v1/runs/" + ok_id + "/retry");
  EXPECT_EQ(r2.status, 409);
  EXPECT_EQ(r2.json()["allowed"], "failed, cancelled");
}

TEST(Runs, ListFiltersAndKeysetPagination) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  std::set<std::string> ids;
  for (int s = 1; s <= 7; ++s) ids.insert(c.post_json("/v1/runs", tiny_run(s)).json()["id"].get<std::string>());
  auto other = tiny_run(1);
  other["phi"] = 0.75;
  c.post_json("/v1/runs", other);
  std::set<std::string> seen;
  std::string cursor;
  int pages = 0;
  for (;;) {
    auto page = c.get("/v1/runs?phi=0.7&state=queued&limit=3" + (cursor.empty() ? "" : "&cursor=" + cursor)).json();
    ++pages;
    for (const auto& r : page["runs"]) EXPECT_TRUE(seen.insert(r["id"].get<std::string>()).second);
    if (page["next_cursor"].is_null()) break;
    cursor = page["next_cursor"];
  }
  EXPECT_EQ(seen, ids);
  EXPECT_EQ(pages, 3);
  EXPECT_EQ(c.get("/v1/runs?phi=0.75").json()["runs"].size(), 1u);
  EXPECT_EQ(c.get("/v1/runs?state=done").json()["runs"].size(), 0u);
  EXPECT_EQ(c.get("/v1/runs?eps=0.05&L=8&shear_rate=0.1").json()["runs"].size(), 8u);
}
