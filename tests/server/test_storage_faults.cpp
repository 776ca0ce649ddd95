// Storage faults through a real daemon whose store lives on a tiny real tmpfs that the test fills to the
// last byte: writes are refused with 507 and change nothing, reads keep working, a result that cannot be
// stored waits in memory and is stored once space returns (or, if the daemon stops first, the run is
// queued again at the next start), and the dispatcher backs off instead of retrying and logging every
// second. Mounting needs root (as here and in CI); without it these tests are skipped and the store-level
// test in test_store.cpp drives the same SQLITE_FULL path through PRAGMA max_page_count.
#include <gtest/gtest.h>

#include <map>
#include <thread>

#include "test_support.h"
#include "tiny_disk.h"

using namespace wgtest;
using namespace std::chrono_literals;

namespace {

constexpr std::size_t kDiskBytes = 8u << 20;

std::size_t count(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

// The stored part of a run record (without the live progress of running runs).
nlohmann::json stored(const Client& c, const std::string& id) {
  auto j = c.get("/v1/runs/" + id).json();
  for (const char* live : {"progress", "eta_seconds", "executor_state", "executor_reason"}) j.erase(live);
  return j;
}

void expect_insufficient_storage(const Response& r, const std::string& what) {
  EXPECT_EQ(r.status, 507) << what << ": " << r.body;
  EXPECT_EQ(r.header("content-type"), "application/problem+json") << what;
  const auto j = nlohmann::json::parse(r.body, nullptr, false);
  ASSERT_TRUE(j.is_object()) << what << ": " << r.body;
  EXPECT_EQ(j["type"], "urn:wetgran:problem:insufficient-storage") << what;
  EXPECT_EQ(j["status"], 507) << what;
  EXPECT_EQ(j["title"], "Insufficient Storage") << what;
  const std::string detail = j["detail"];
  EXPECT_NE(detail.find("disk is full"), std::string::npos) << detail;
  for (const char* sqlite_text : {"database or disk", "step", "SQLITE", "sqlite"})
    EXPECT_EQ(detail.find(sqlite_text), std::string::npos) << what << ": " << detail;
}

// Waits until the run is running and its computation has started. Runs with strain 150 compute for a few
// seconds: long enough to fill the disk before they end.
bool computing(const Client& c, const std::string& id) {
  return wait_for(
      [&] {
        auto r = c.get("/v1/runs/" + id).json();
        return r["state"] == "running" && r.value("executor_state", "") == "running";
      },
      60s);
}

}  // namespace

TEST(StorageFaults, FullDiskRefusesWritesWith507ServesReadsAndChangesNothing) {
  TempDir dir;
  TinyDisk disk(dir.path() / "disk", kDiskBytes);
  if (!disk.mounted()) GTEST_SKIP() << disk.why_not() << "; test_store.cpp covers SQLITE_FULL via max_page_count";
  Daemon d(dir, {"--workers", "1"}, "disk/wetgran.db");
  d.start();
  auto c = d.client();
  const std::string done_id = c.post_json("/v1/runs", tiny_run(1)).json()["id"];
  ASSERT_EQ(wait_state(c, done_id, {"done", "failed"})["state"], "done");
  const std::string cancelled_id = c.post_json("/v1/runs", tiny_run(2, 5000)).json()["id"];
  ASSERT_TRUE(computing(c, cancelled_id));
  ASSERT_EQ(c.del("/v1/runs/" + cancelled_id).status, 200);
  ASSERT_TRUE(wait_for([&] { return c.get("/v1/health").json()["running"] == 0; }, 30s));
  const std::string long_id = c.post_json("/v1/runs", tiny_run(3, 5000)).json()["id"];
  ASSERT_TRUE(computing(c, long_id));  // holds the only worker
  const std::string queued_id = c.post_json("/v1/runs", tiny_run(4)).json()["id"];
  const std::string sweep_id = c.post_json("/v1/sweeps", {{"phi", {0.7}}, {"eps", {0.05}}, {"shear_rate", {0.1}},
                                                          {"L", 8}, {"seeds", 1}, {"strain", 3}, {"strain_skip", 1}})
                                   .json()["id"];
  const std::vector<std::string> ids = {done_id, cancelled_id, queued_id};
  std::map<std::string, nlohmann::json> before;
  for (const auto& id : ids) before[id] = stored(c, id);
  const std::string result_before = c.get("/v1/runs/" + done_id + "/result").body;
  const std::string sweep_before = c.get("/v1/sweeps/" + sweep_id).body;
  ASSERT_EQ(before[queued_id]["state"], "queued");

  ASSERT_GT(disk.fill(), 0u);
  expect_insufficient_storage(c.post_json("/v1/runs", tiny_run(10)), "new run");
  expect_insufficient_storage(
      c.post_json("/v1/sweeps", {{"phi", {0.7, 0.75}}, {"eps", {0.05}}, {"shear_rate", {0.1, 0.2}}, {"L", 8},
                                 {"seeds", 3}, {"strain", 3}, {"strain_skip", 1}}),
      "new sweep");
  expect_insufficient_storage(c.del("/v1/runs/" + queued_id), "cancel of a queued run");
  expect_insufficient_storage(c.post_json("/v1/runs/" + cancelled_id + "/retry", nlohmann::json::object()),
                              "retry of a cancelled run");
  EXPECT_EQ(c.post_json("/v1/runs", tiny_run(1)).status, 200);  // a duplicate needs no write

  // Reads keep working and show nothing changed.
  for (const auto& id : ids) EXPECT_EQ(stored(c, id), before[id]) << id;
  EXPECT_EQ(c.get("/v1/runs/" + done_id + "/result").body, result_before);
  EXPECT_EQ(c.get("/v1/sweeps/" + sweep_id).body, sweep_before);
  EXPECT_EQ(c.get("/v1/runs?limit=100").json()["runs"].size(), 5u);
  auto h = c.get("/v1/health").json();
  EXPECT_EQ(h["store"], "write-failing") << h.dump();
  EXPECT_EQ(h["store_reason"], "disk full") << h.dump();
  EXPECT_EQ(count(d.log(), "store writes failing"), 1u) << d.log();  // once per episode, not per write

  disk.free_space();
  auto r = c.post_json("/v1/runs", tiny_run(10));
  EXPECT_EQ(r.status, 202) << r.body;
  EXPECT_EQ(c.get("/v1/health").json()["store"], "ok");
  EXPECT_EQ(count(d.log(), "store writes recovered"), 1u) << d.log();
  EXPECT_EQ(count(d.log(), "store writes failing"), 1u) << d.log();
  for (const auto& id : ids) EXPECT_EQ(stored(c, id), before[id]) << id;
  EXPECT_EQ(c.get("/v1/runs/" + done_id + "/result").body, result_before);
  EXPECT_EQ(c.del("/v1/runs/" + long_id).status, 200);
  EXPECT_EQ(d.terminate(), 0);
}

TEST(StorageFaults, ResultThatCannotBeStoredWaitsInMemoryAndIsStoredWhenSpaceReturns) {
  TempDir dir;
  TinyDisk disk(dir.path() / "disk", kDiskBytes);
  if (!disk.mounted()) GTEST_SKIP() << disk.why_not() << "; test_store.cpp covers SQLITE_FULL via max_page_count";
  Daemon d(dir, {"--workers", "1", "--log-level", "debug"}, "disk/wetgran.db");
  d.start();
  auto c = d.client();
  const std::string id = c.post_json("/v1/runs", tiny_run(1, 150)).json()["id"];
  const std::string next_id = c.post_json("/v1/runs", tiny_run(2)).json()["id"];
  ASSERT_TRUE(computing(c, id));
  ASSERT_GT(disk.fill(), 0u);

  // The computation ends; its result cannot be stored and waits.
  const std::string waits = "run " + id + ": its outcome (done) cannot be stored (disk full)";
  ASSERT_TRUE(wait_for([&] { return d.log().find(waits) != std::string::npos; }, 120s)) << d.log();
  auto r = c.get("/v1/runs/" + id).json();
  EXPECT_EQ(r["state"], "running");  // the store cannot be changed
  EXPECT_EQ(r["executor_state"], "storing") << r.dump();
  auto h = c.get("/v1/health").json();
  EXPECT_EQ(h["running"], 0) << h.dump();  // its worker is free
  EXPECT_EQ(h["outcomes_waiting"], 1) << h.dump();
  EXPECT_EQ(h["store"], "write-failing") << h.dump();

  // While the disk stays full the dispatcher backs off (1, 2, 4, 8 s): it does not retry, or log, every
  // second, and claims no further run.
  const std::size_t attempts_before = count(d.log(), "store writes failing: next attempt in");
  std::this_thread::sleep_for(10s);
  const std::string log = d.log();
  const std::size_t attempts = count(log, "store writes failing: next attempt in") - attempts_before;
  EXPECT_GE(attempts, 2u) << log;
  EXPECT_LE(attempts, 5u) << log;
  EXPECT_EQ(count(log, "store writes failing: disk full"), 1u) << log;
  EXPECT_EQ(count(log, "cannot be stored"), 1u) << log;
  EXPECT_EQ(count(log, "dispatch failed"), 0u) << log;
  EXPECT_EQ(c.get("/v1/runs/" + next_id).json()["state"], "queued");

  // Space returns: the kept result is stored (no recomputation), then the queue moves on.
  disk.free_space();
  r = wait_state(c, id, {"done", "failed"}, 60s);
  EXPECT_EQ(r["state"], "done") << r.dump();
  EXPECT_EQ(r["attempts"], 1);
  auto result = c.get("/v1/runs/" + id + "/result");
  EXPECT_EQ(result.status, 200);
  EXPECT_EQ(result.json()["status"], "ok");
  EXPECT_EQ(wait_state(c, next_id, {"done", "failed"})["state"], "done");
  h = c.get("/v1/health").json();
  EXPECT_EQ(h["store"], "ok") << h.dump();
  EXPECT_EQ(h["outcomes_waiting"], 0);
  EXPECT_NE(d.log().find("run " + id + ": its outcome (done) was stored after"), std::string::npos) << d.log();
  EXPECT_EQ(count(d.log(), "store writes recovered"), 1u) << d.log();
  EXPECT_EQ(d.terminate(), 0);
}

TEST(StorageFaults, DaemonStoppedWhileAResultWaitsQueuesTheRunAgainAtTheNextStart) {
  TempDir dir;
  TinyDisk disk(dir.path() / "disk", kDiskBytes);
  if (!disk.mounted()) GTEST_SKIP() << disk.why_not() << "; test_store.cpp covers SQLITE_FULL via max_page_count";
  std::string id;
  {
    Daemon d(dir, {"--workers", "1"}, "disk/wetgran.db");
    d.start();
    auto c = d.client();
    id = c.post_json("/v1/runs", tiny_run(3, 150)).json()["id"];
    ASSERT_TRUE(computing(c, id));
    ASSERT_GT(disk.fill(), 0u);
    ASSERT_TRUE(wait_for([&] { return d.log().find("cannot be stored") != std::string::npos; }, 120s)) << d.log();
    EXPECT_EQ(d.terminate(), 0);
    EXPECT_NE(d.log().find("1 runs' outcomes could not be stored"), std::string::npos) << d.log();
  }
  disk.free_space();
  Daemon d(dir, {"--workers", "1"}, "disk/wetgran.db");
  d.start();
  auto c = d.client();
  EXPECT_NE(d.log().find("recovered 1 interrupted runs"), std::string::npos) << d.log();
  auto r = wait_state(c, id, {"done", "failed"}, 120s);
  EXPECT_EQ(r["state"], "done") << r.dump();
  EXPECT_EQ(r["attempts"], 2);
  EXPECT_EQ(d.terminate(), 0);
}
