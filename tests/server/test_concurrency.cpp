// 200 concurrent submissions: every distinct run is stored exactly once, and each duplicate is
// answered with the stored run.
#include <gtest/gtest.h>

#include <atomic>
#include <latch>
#include <mutex>
#include <set>
#include <thread>

#include "test_support.h"

using namespace wgtest;

TEST(Concurrency, TwoHundredConcurrentSubmissionsStoredExactlyOnce) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0", "--http-threads", "4"});
  d.start();
  auto c = d.client();
  constexpr int kThreads = 200;  // 200 simultaneous submissions of 100 distinct runs, each twice
  std::latch go(kThreads);
  std::atomic<int> created{0}, deduplicated{0}, other{0};
  std::mutex mu;
  std::map<int, std::set<std::string>> ids_by_seed;
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      go.arrive_and_wait();
      {
        const int seed = 1 + t % 100;
        try {
          auto r = c.post_json("/v1/runs", tiny_run(seed));
          if (r.status == 202) ++created;
          else if (r.status == 200 && r.json()["deduplicated"] == true) ++deduplicated;
          else ++other;
          std::lock_guard<std::mutex> g(mu);
          ids_by_seed[seed].insert(r.json()["id"].get<std::string>());
        } catch (...) {
          ++other;
        }
      }
    });
  }
  for (auto& th : threads) th.join();
  EXPECT_EQ(other, 0);
  EXPECT_EQ(created, 100);
  EXPECT_EQ(deduplicated, 100);
  EXPECT_EQ(ids_by_seed.size(), 100u);
  for (const auto& [seed, ids] : ids_by_seed) EXPECT_EQ(ids.size(), 1u) << seed;
  auto list = c.get("/v1/runs?limit=1000").json()["runs"];
  EXPECT_EQ(list.size(), 100u);
  std::set<std::string> unique;
  for (const auto& r : list) unique.insert(r["id"].get<std::string>());
  EXPECT_EQ(unique.size(), 100u);
  EXPECT_EQ(c.get("/v1/health").json()["runs"]["queued"], 100);
}
