// Crash safety: kill -9 during runs, restart on the same file: every interrupted run is queued again
// and completes; nothing done is lost or duplicated. SIGTERM stops gracefully and keeps runs queued.
#include <gtest/gtest.h>

#include <set>

#include "test_support.h"

using namespace wgtest;
using namespace std::chrono_literals;

TEST(CrashSafety, KillNineDuringRunsThenRestartCompletesEverythingOnce) {
  TempDir dir;
  std::string quick_id, quick_finished;
  std::vector<std::string> ids;
  {
    Daemon d(dir, {"--workers", "2"});
    d.start();
    auto c = d.client();
    quick_id = c.post_json("/v1/runs", tiny_run(100)).json()["id"];
    auto q = wait_state(c, quick_id, {"done", "failed"});
    ASSERT_EQ(q["state"], "done");
    quick_finished = q["finished_at"];
    for (int s = 1; s <= 4; ++s) ids.push_back(c.post_json("/v1/runs", tiny_run(s, 60)).json()["id"]);
    ASSERT_TRUE(wait_for(
        [&] {
          auto h = c.get("/v1/health").json();
          if (h["runs"]["running"] != 2) return false;
          for (const auto& id : ids) {
            auto r = c.get("/v1/runs/" + id).json();
            if (r["state"] == "running" && r["progress"].get<double>() > 0.05) return true;
          }
          return false;
        },
        30s));
    d.kill9();
  }
  EXPECT_EQ(sql_scalar(dir.file("wetgran.db"), "SELECT count(*) FROM runs WHERE state = 'running'"), 2);
  {
    Daemon d(dir, {"--workers", "2"});
    d.start();
    auto c = d.client();
    EXPECT_NE(d.log().find("recovered 2 interrupted runs"), std::string::npos) << d.log();
    int restarted = 0;
    for (const auto& id : ids) {
      auto r = wait_state(c, id, {"done", "failed"}, 90s);
      EXPECT_EQ(r["state"], "done") << r.dump();
      if (r["attempts"].get<int>() >= 2) ++restarted;
      EXPECT_EQ(c.get("/v1/runs/" + id + "/result").status, 200);
    }
    EXPECT_EQ(restarted, 2);
    auto q = c.get("/v1/runs/" + quick_id).json();
    EXPECT_EQ(q["state"], "done");
    EXPECT_EQ(q["finished_at"], quick_finished);  // nothing done is redone
    EXPECT_EQ(q["attempts"], 1);
    auto list = c.get("/v1/runs?limit=100").json()["runs"];
    EXPECT_EQ(list.size(), 5u);
    EXPECT_EQ(d.terminate(), 0);
  }
  const std::string db = dir.file("wetgran.db");
  EXPECT_EQ(sql_scalar(db, "SELECT count(*) FROM runs"), 5);
  EXPECT_EQ(sql_scalar(db, "SELECT count(*) FROM results"), 5);
  EXPECT_EQ(sql_scalar(db, "SELECT count(DISTINCT run_seq) FROM digests"), 5);
  EXPECT_EQ(sql_scalar(db, "SELECT count(*) FROM runs r LEFT JOIN results x ON x.run_seq = r.seq "
                       "WHERE (r.state = 'done') != (x.run_seq IS NOT NULL)"),
            0);  // done <=> has its result
}

TEST(CrashSafety, SigtermStopsGracefullyAndRunsStayQueued) {
  TempDir dir;
  std::string id;
  {
    Daemon d(dir, {"--workers", "1"});
    d.start();
    auto c = d.client();
    id = c.post_json("/v1/runs", tiny_run(5, 5000)).json()["id"];
    ASSERT_EQ(wait_state(c, id, {"running"})["state"], "running");
    const auto t0 = std::chrono::steady_clock::now();
    EXPECT_EQ(d.terminate(), 0);
    EXPECT_LT(std::chrono::steady_clock::now() - t0, 10s);
    EXPECT_NE(d.log().find("shutdown complete"), std::string::npos) << d.log();
  }
  EXPECT_EQ(sql_scalar(dir.file("wetgran.db"), "SELECT count(*) FROM runs WHERE state = 'queued'"), 1);
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto r = d.client().get("/v1/runs/" + id).json();
  EXPECT_EQ(r["state"], "queued");
}

TEST(CrashSafety, CancelAndResubmitCyclesAreNotCountedAsInterruptions) {
  TempDir dir;
  std::string id;
  {
    Daemon d(dir, {"--workers", "1"});
    d.start();
    auto c = d.client();
    const auto long_run = tiny_run(7, 5000);
    id = c.post_json("/v1/runs", long_run).json()["id"];
    for (int cycle = 0; cycle < 5; ++cycle) {
      ASSERT_EQ(wait_state(c, id, {"running"})["state"], "running") << "cycle " << cycle;
      ASSERT_EQ(c.del("/v1/runs/" + id).status, 200);
      auto again = c.post_json("/v1/runs", long_run);
      ASSERT_EQ(again.status, 202) << again.body;
      EXPECT_EQ(again.json()["attempts"], 0);
    }
    nlohmann::json r;
    ASSERT_TRUE(wait_for(
        [&] {
          r = c.get("/v1/runs/" + id).json();
          return r["state"] == "running" && r.value("executor_state", "") == "running";
        },
        60s));
    EXPECT_EQ(r["attempts"], 1) << r.dump();
    d.kill9();
  }
  Daemon d(dir, {"--workers", "0"});  // --max-attempts 5: five cycles and one crash must not fail it
  d.start();
  EXPECT_NE(d.log().find("recovered 1 interrupted runs"), std::string::npos) << d.log();
  auto r = d.client().get("/v1/runs/" + id).json();
  EXPECT_EQ(r["state"], "queued") << r.dump();
  EXPECT_EQ(r["attempts"], 1);
}
