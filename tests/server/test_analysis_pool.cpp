// Analysis off the HTTP threads: the AnalysisPool's admission bound and shutdown, and a real daemon that
// answers GET /v1/health at once while a slow fit is being computed, and answers 503 "analysis-busy" with
// Retry-After when its analysis pool is full. The slow fit: a threshold other than the stored digests'
// makes the daemon re-digest every stored result of the slice (store filled in-process through the
// Store class with real engine results, then served by a real wgserverd).
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <future>
#include <latch>
#include <thread>
#include <vector>

#include "daemon/analysis_pool.h"
#include "store/ingest.h"
#include "store/store.h"
#include "test_support.h"
#include "wetgran/engine.h"
#include "wetgran/run/run_spec.h"

using namespace wgtest;
using wetgran::server::AnalysisPool;
using Clock = std::chrono::steady_clock;

namespace {

constexpr double kEps = 0.05, kL = 8;

// Fills `db` with done runs of the (eps, L) = (kEps, kL) slice at phi 0.7: three shear rates, one real
// engine result each, stored under `seeds` seeds (the same result under each id: what matters here is
// the work of digesting it). Re-digesting them all takes seconds.
void fill_store(const std::string& db, int seeds) {
  wetgran::server::Store store(db);
  int made = 0;
  for (double rate : {0.05, 0.1, 0.2}) {
    wetgran::RunSpec spec;
    spec.phi = 0.7;
    spec.eps = kEps;
    spec.shear_rate = rate;
    spec.L = kL;
    spec.strain = 2.0;
    spec.strain_skip = 0.5;
    spec.snapshots = 150;
    spec.frame = false;
    const auto completion = wetgran::server::make_completion(wetgran::to_json(wetgran::run_simulation(spec)),
                                                             wetgran::spec_hash(spec), 1.0, 1.0);
    for (int seed = 1; seed <= seeds; ++seed) {
      spec.seed = static_cast<std::uint64_t>(seed);
      ASSERT_TRUE(store.runs().import_done(spec, 0, completion, 1.7e9 + made++));
    }
  }
}

// A fit of the slice that re-digests every stored result: each distinct threshold misses the caches.
std::string slow_fit(int n) {
  return "/v1/fits?eps=0.05&L=8&phi=0.7&threshold=0." + std::to_string(31 + n);
}

constexpr int kSeeds = 100;  // 300 runs: a re-digest of the slice takes over a second

}  // namespace

TEST(AnalysisPool, AdmitsThreadsPlusWaitingAndRefusesTheNext) {
  AnalysisPool pool(1, 1);
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  std::atomic<int> ran{0};
  auto blocking = [&] {
    released.wait();
    ++ran;
  };
  ASSERT_TRUE(pool.try_submit(blocking));  // computing (or about to)
  ASSERT_TRUE(pool.try_submit(blocking));  // waiting
  EXPECT_EQ(pool.admitted(), 2u);
  EXPECT_FALSE(pool.try_submit([&] { ran += 100; }));  // full: dropped unrun
  release.set_value();
  ASSERT_TRUE(wait_for([&] { return pool.admitted() == 0; }, std::chrono::seconds(10)));
  EXPECT_EQ(ran, 2);
  std::promise<void> done;
  ASSERT_TRUE(pool.try_submit([&] { done.set_value(); }));  // room again
  done.get_future().wait();
}

TEST(AnalysisPool, ShutdownFinishesTheRunningJobAndDropsTheWaiting) {
  AnalysisPool pool(1, 1000);
  std::promise<void> release;
  std::promise<void> started;
  std::atomic<bool> first_done{false}, second_ran{false};
  auto token = std::make_shared<int>(0);  // held by the waiting job: freed when it is dropped
  ASSERT_TRUE(pool.try_submit([&] {
    started.set_value();
    release.get_future().wait();
    first_done = true;
  }));
  ASSERT_TRUE(pool.try_submit([&second_ran, token] { second_ran = true; }));
  started.get_future().wait();
  std::weak_ptr<int> watch = token;
  token.reset();
  std::thread stopper([&] { pool.shutdown(); });
  std::atomic<int> late{0};  // jobs admitted while polling, before the shutdown began: dropped as well
  ASSERT_TRUE(wait_for([&] { return !pool.try_submit([&late] { ++late; }); }, std::chrono::seconds(10)));
  release.set_value();  // shutdown has stopped the pool: the running job finishes, nothing else starts
  stopper.join();
  EXPECT_TRUE(first_done);
  EXPECT_FALSE(second_ran);
  EXPECT_EQ(late, 0);
  EXPECT_TRUE(watch.expired());
  EXPECT_FALSE(pool.try_submit([] {}));
}

TEST(AnalysisPool, HealthAnswersAtOnceWhileASlowFitIsComputed) {
  TempDir dir;
  fill_store(dir.file("wetgran.db"), kSeeds);
  // One HTTP thread: a fit computed on it would hold every other request until it is done.
  Daemon d(dir, {"--workers", "0", "--http-threads", "1", "--log-level", "warn"});
  d.start();
  auto c = d.client();

  std::atomic<bool> fit_done{false};
  Clock::time_point fit_end;
  int fit_status = 0;
  std::size_t fit_runs = 0;
  const auto fit_start = Clock::now();
  std::thread fit([&] {
    auto r = c.get(slow_fit(0));
    fit_end = Clock::now();
    fit_status = r.status;
    if (r.status == 200) fit_runs = r.json()["runs_done"].get<std::size_t>();
    fit_done = true;
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the fit request has reached the daemon
  double worst_ms = 0;
  for (int i = 0; i < 5; ++i) {
    const auto t0 = Clock::now();
    auto h = c.get("/v1/health");
    worst_ms = std::max(worst_ms, std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    EXPECT_EQ(h.status, 200);
    EXPECT_EQ(h.json()["runs"]["done"], 3 * kSeeds);
  }
  const bool fit_still_running = !fit_done;
  fit.join();
  const double fit_ms = std::chrono::duration<double, std::milli>(fit_end - fit_start).count();
  EXPECT_EQ(fit_status, 200);
  EXPECT_EQ(fit_runs, static_cast<std::size_t>(3 * kSeeds));
  // The health requests overlapped the fit (else this test shows nothing) and none waited for it.
  EXPECT_TRUE(fit_still_running) << "the health requests did not overlap the fit (" << fit_ms << " ms)";
  EXPECT_LT(worst_ms, 200.0) << "GET /v1/health waited for the fit (" << fit_ms << " ms)";
}

TEST(AnalysisPool, FullPoolAnswers503WithRetryAfter) {
  TempDir dir;
  fill_store(dir.file("wetgran.db"), kSeeds);
  Daemon d(dir, {"--workers", "0", "--analysis-threads", "1", "--analysis-queue", "1", "--log-level", "warn"});
  d.start();
  auto c = d.client();
  constexpr int kRequests = 6;
  std::latch go(kRequests);
  std::vector<Response> answers(kRequests);
  std::vector<std::thread> threads;
  for (int i = 0; i < kRequests; ++i)
    threads.emplace_back([&, i] {
      go.arrive_and_wait();
      answers[static_cast<std::size_t>(i)] = c.get(slow_fit(i));
    });
  for (auto& t : threads) t.join();
  int ok = 0, busy = 0;
  for (const auto& r : answers) {
    if (r.status == 200) {
      ++ok;
      continue;
    }
    ASSERT_EQ(r.status, 503) << r.body;
    ++busy;
    EXPECT_EQ(r.header("retry-after"), "1");
    EXPECT_EQ(r.header("content-type"), "application/problem+json");
    const auto p = r.json();
    EXPECT_EQ(p["type"], "urn:wetgran:problem:analysis-busy");
    EXPECT_EQ(p["status"], 503);
    EXPECT_EQ(p["instance"], "/v1/fits");
    EXPECT_TRUE(p.contains("field") && p["field"].is_null());
  }
  // One computing and one waiting are admitted; the others arrived while those two were in the pool.
  EXPECT_EQ(ok, 2);
  EXPECT_EQ(busy, kRequests - 2);
  // The pool takes requests again once it has room, and the daemon still serves.
  EXPECT_EQ(c.get("/v1/fits?eps=0.05&L=8&phi=0.7").status, 200);
  EXPECT_EQ(c.get("/v1/health").status, 200);
}
