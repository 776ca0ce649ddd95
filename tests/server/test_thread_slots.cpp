// Worker slots count threads: with --workers N a local run with `threads` T takes T of the N slots while it
// computes. Observed on a real daemon through the API (run states, started_at and finished_at, /v1/health),
// never by timing: a threads 2 run never computes beside another run of a 2-slot daemon, two threads 1 runs
// do, the head of the queue is not overtaken while it waits for its slots, a run with more threads than the
// daemon has slots is refused at submission (runs, sweeps, studies), and a stored one is passed over. The
// store's claim with a decision (Store::claim_next_if) is tested on a real SQLite file.
#include <gtest/gtest.h>
#include <sqlite3.h>

#include <chrono>
#include <ctime>
#include <string>

#include "store/store.h"
#include "test_support.h"
#include "wetgran/run/run_spec.h"

using namespace wgtest;
using namespace std::chrono_literals;
using wetgran::server::ClaimDecision;
using wetgran::server::RunRow;
using wetgran::server::Store;

namespace {

// A run at L 30 (870 disks, 4 list blocks: up to 4 threads); strain 1 computes in about a second.
nlohmann::json box_run(int seed, int threads, double strain) {
  nlohmann::json j = {{"phi", 0.78},       {"eps", 0.05},      {"shear_rate", 0.1}, {"L", 30},
                      {"seed", seed},      {"strain", strain}, {"strain_skip", strain / 2}, {"snapshots", 2}};
  if (threads != 1) j["threads"] = threads;
  return j;
}

// Seconds since the epoch of an API time ("2024-05-01T12:00:00.123Z").
double api_time(const nlohmann::json& t) {
  const std::string s = t.get<std::string>();
  std::tm tm{};
  strptime(s.c_str(), "%Y-%m-%dT%H:%M:%S", &tm);
  const double frac = s.size() > 20 ? std::stod(s.substr(19, s.size() - 20)) : 0.0;
  return static_cast<double>(timegm(&tm)) + frac;
}

struct Interval {
  double start, end;
};

Interval interval_of(const Client& c, const std::string& id) {
  const auto r = c.get("/v1/runs/" + id).json();
  return {api_time(r.at("started_at")), api_time(r.at("finished_at"))};
}

bool overlap(const Interval& a, const Interval& b) { return a.start < b.end && b.start < a.end; }

std::string submit(const Client& c, const nlohmann::json& run) {
  const auto r = c.post_json("/v1/runs", run);
  EXPECT_EQ(r.status, 202) << r.body;
  return r.json().value("id", std::string());
}

}  // namespace

// A runs; B (threads 2) is queued behind it, C (threads 1) behind B. With one slot free B waits for A's end,
// and C, which would fit that slot, waits behind B: strict order, B is not overtaken.
TEST(ThreadSlots, ATwoThreadRunTakesBothSlotsAndIsNotOvertaken) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  const std::string a = submit(c, box_run(1, 1, 3));
  ASSERT_TRUE(wait_for([&] { return c.get("/v1/runs/" + a).json()["progress"].get<double>() > 0; }, 60s)) << d.log();
  const std::string b = submit(c, box_run(2, 2, 1));
  const std::string cc = submit(c, box_run(3, 1, 1));
  // While A computes, B waits for its second slot and C waits behind B.
  auto h = c.get("/v1/health").json();
  EXPECT_EQ(c.get("/v1/runs/" + a).json()["state"], "running") << h.dump();
  EXPECT_EQ(c.get("/v1/runs/" + b).json()["state"], "queued") << h.dump();
  EXPECT_EQ(c.get("/v1/runs/" + cc).json()["state"], "queued") << h.dump();
  EXPECT_EQ(h["slots_in_use"], 1) << h.dump();
  // While B computes it holds both slots.
  nlohmann::json during_b;
  ASSERT_TRUE(wait_for([&] {
    if (c.get("/v1/runs/" + b).json()["state"] != "running") return false;
    during_b = c.get("/v1/health").json();
    return true;
  }, 60s)) << d.log();
  EXPECT_EQ(during_b["slots_in_use"], 2) << during_b.dump();
  for (const auto& id : {a, b, cc}) ASSERT_EQ(wait_state(c, id, {"done", "failed"}, 120s)["state"], "done") << d.log();
  const Interval ia = interval_of(c, a), ib = interval_of(c, b), ic = interval_of(c, cc);
  EXPECT_FALSE(overlap(ia, ib)) << "A [" << ia.start << ", " << ia.end << "] B [" << ib.start << ", " << ib.end << "]";
  EXPECT_FALSE(overlap(ib, ic)) << "B [" << ib.start << ", " << ib.end << "] C [" << ic.start << ", " << ic.end << "]";
  EXPECT_GE(ic.start, ib.end) << "C overtook B";
  EXPECT_EQ(d.terminate(), 0);
}

TEST(ThreadSlots, TwoOneThreadRunsComputeTogether) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  // One sweep: both runs are claimed in one pass of the dispatcher.
  nlohmann::json sweep = box_run(0, 1, 2);
  sweep.erase("seed");
  for (const char* k : {"phi", "eps", "shear_rate"}) sweep[k] = nlohmann::json::array({sweep[k]});
  sweep["seeds"] = 2;
  const auto r = c.post_json("/v1/sweeps", sweep);
  ASSERT_EQ(r.status, 202) << r.body;
  const std::string a = r.json()["runs"][0]["id"], b = r.json()["runs"][1]["id"];
  nlohmann::json both;
  EXPECT_TRUE(wait_for([&] {
    both = c.get("/v1/health").json();
    return both["running"] == 2;
  }, 60s)) << both.dump();
  EXPECT_EQ(both["slots_in_use"], 2) << both.dump();
  for (const auto& id : {a, b}) ASSERT_EQ(wait_state(c, id, {"done", "failed"}, 120s)["state"], "done") << d.log();
  EXPECT_TRUE(overlap(interval_of(c, a), interval_of(c, b)));
  EXPECT_EQ(d.terminate(), 0);
}

TEST(ThreadSlots, MoreThreadsThanSlotsAreRefusedAtSubmission) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  auto r = c.post_json("/v1/runs", box_run(1, 3, 1));
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "threads") << r.body;
  EXPECT_EQ(r.json()["allowed"], "[1, 2]") << r.body;
  EXPECT_NE(r.json()["detail"].get<std::string>().find("--workers"), std::string::npos) << r.body;

  nlohmann::json sweep = box_run(0, 3, 1);
  sweep.erase("seed");
  for (const char* k : {"phi", "eps", "shear_rate"}) sweep[k] = nlohmann::json::array({sweep[k]});
  sweep["seeds"] = 2;
  r = c.post_json("/v1/sweeps", sweep);
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "threads") << r.body;

  nlohmann::json point = box_run(0, 3, 1);
  for (const char* k : {"seed", "shear_rate"}) point.erase(k);
  const nlohmann::json study = {{"point", point},
                                {"target", {{"sigma_a_abs_err", 10}}},
                                {"budget", {{"cpu_seconds", 1000}}},
                                {"design", {{"shear_rates", {0.05, 0.1, 0.2}}, {"seeds_per_rate", 2}}}};
  r = c.post_json("/v1/studies", study);
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "point.threads") << r.body;  // a study names the fields of its point so

  // As many threads as slots is fine; nothing refused was stored.
  r = c.post_json("/v1/runs", box_run(1, 2, 0.2));
  EXPECT_EQ(r.status, 202) << r.body;
  const auto health = c.get("/v1/health").json();
  int stored = 0;
  for (const auto& [state, n] : health["runs"].items()) stored += n.get<int>();
  EXPECT_EQ(stored, 1) << health.dump();
  EXPECT_EQ(d.terminate(), 0);
}

// A queue-only daemon (--workers 0) computes nothing and refuses no threads; a later daemon with 2 slots passes
// over the stored threads 3 run, which stays queued, and computes the run behind it.
TEST(ThreadSlots, AStoredRunWiderThanTheDaemonStaysQueuedAndHoldsNothingUp) {
  TempDir dir;
  std::string wide, narrow;
  {
    Daemon d(dir, {"--workers", "0"});
    d.start();
    auto c = d.client();
    wide = submit(c, box_run(1, 3, 0.2));
    narrow = submit(c, box_run(2, 1, 0.2));
    EXPECT_EQ(d.terminate(), 0);
  }
  Daemon d(dir, {"--workers", "2"});
  d.start();
  auto c = d.client();
  EXPECT_EQ(wait_state(c, narrow, {"done", "failed"}, 60s)["state"], "done") << d.log();
  EXPECT_EQ(c.get("/v1/runs/" + wide).json()["state"], "queued");
  EXPECT_TRUE(wait_for([&] { return d.log().find("run " + wide + " needs 3 worker slots") != std::string::npos; }, 10s))
      << d.log();
  EXPECT_EQ(d.terminate(), 0);
}

// The claim reads a queued run's parameters once, for its slots and its job: a stored run whose parameters no
// longer validate fails naming the field when it is claimed, and the run behind it computes.
TEST(ThreadSlots, AStoredRunWithInvalidParametersFailsWhenClaimed) {
  TempDir dir;
  std::string bad, good;
  {
    Daemon d(dir, {"--workers", "0"});
    d.start();
    auto c = d.client();
    bad = submit(c, box_run(1, 1, 0.2));
    good = submit(c, box_run(2, 1, 0.2));
    EXPECT_EQ(d.terminate(), 0);
  }
  {
    sqlite3* h = nullptr;
    ASSERT_EQ(sqlite3_open(dir.file("wetgran.db").c_str(), &h), SQLITE_OK);
    const std::string sql = "UPDATE runs SET params = json_set(params, '$.phi', 5) WHERE id = '" + bad + "'";
    EXPECT_EQ(sqlite3_exec(h, sql.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sqlite3_errmsg(h);
    sqlite3_close(h);
  }
  Daemon d(dir, {"--workers", "1"});
  d.start();
  auto c = d.client();
  const auto rec = wait_state(c, bad, {"done", "failed"}, 60s);
  ASSERT_EQ(rec["state"], "failed") << rec.dump();
  const std::string error = rec["error"];
  EXPECT_NE(error.find("stored parameters are invalid"), std::string::npos) << error;
  EXPECT_NE(error.find("phi"), std::string::npos) << error;
  EXPECT_EQ(wait_state(c, good, {"done", "failed"}, 60s)["state"], "done") << d.log();
  EXPECT_EQ(d.terminate(), 0);
}

// Store::claim_next_if offers the queued runs in queue order: Skip passes over one (it stays queued in its
// place), Wait claims nothing, Claim claims the run offered.
TEST(ThreadSlots, ClaimWithADecisionSkipsWaitsOrClaimsInQueueOrder) {
  TempDir dir;
  Store s(dir.file("s.db"));
  std::vector<std::string> ids;
  for (int seed = 1; seed <= 3; ++seed)
    ids.push_back(s.runs().submit(wetgran::run_spec_from_json(tiny_run(seed)), 0).run.id);
  std::vector<std::string> offered;
  EXPECT_FALSE(s.runs().claim_next_if([&](const RunRow& r) {
    offered.push_back(r.id);
    return r.id == ids[0] ? ClaimDecision::Skip : ClaimDecision::Wait;
  }));
  EXPECT_EQ(offered, (std::vector<std::string>{ids[0], ids[1]}));
  for (const auto& id : ids) EXPECT_EQ(s.runs().get_run(id)->state, wetgran::server::RunState::Queued);
  auto claimed = s.runs().claim_next_if([&](const RunRow& r) { return r.id == ids[0] ? ClaimDecision::Skip : ClaimDecision::Claim; });
  ASSERT_TRUE(claimed);
  EXPECT_EQ(claimed->id, ids[1]);
  EXPECT_EQ(claimed->state, wetgran::server::RunState::Running);
  EXPECT_EQ(claimed->attempts, 1);
  // The skipped run kept its place at the head.
  EXPECT_EQ(s.runs().claim_next()->id, ids[0]);
  EXPECT_EQ(s.runs().claim_next()->id, ids[2]);
  EXPECT_FALSE(s.runs().claim_next());
}
