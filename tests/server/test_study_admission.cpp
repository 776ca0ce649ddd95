// Studies inside the daemon's admission limits, through a real daemon: the budget is capped by --max-sweep-cpu,
// the starting design is priced against the budget before anything is stored, and a batch the daemon plans
// later is admitted with the study's runs so far as one sweep; a refused batch ends the study out_of_reach.
#include <gtest/gtest.h>

#include <thread>

#include "test_support.h"

using namespace wgtest;
using namespace std::chrono_literals;

namespace {

// A target of 1 %: not met by the starting design of tiny runs, and near enough that the planner adds runs.
nlohmann::json study(nlohmann::json point, double budget) {
  return {{"point", std::move(point)},
          {"target", {{"sigma_a_rel_err", 0.01}}},
          {"budget", {{"cpu_seconds", budget}}},
          {"design", {{"shear_rates", {0.05, 0.1, 0.2}}, {"seeds_per_rate", 3}}},
          {"analysis", {{"threshold", 1000}}}};
}

// Tiny runs (L 8, strain 1), as tests/server/test_studies.cpp.
nlohmann::json tiny_point() {
  return {{"phi", 0.7}, {"eps", 0.05}, {"L", 8}, {"strain", 1}, {"strain_skip", 0.5}, {"snapshots", 5}};
}

// Nothing of a refused study is stored.
void expect_nothing_stored(const Client& c) {
  EXPECT_EQ(c.get("/v1/studies").json()["studies"].size(), 0u);
  EXPECT_EQ(c.get("/v1/runs").json()["runs"].size(), 0u);
}

}  // namespace

TEST(StudyAdmission, TheBudgetIsCappedByTheSweepLimit) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0", "--max-sweep-cpu", "10"});
  d.start();
  auto c = d.client();
  const Response r = c.post_json("/v1/studies", study(tiny_point(), 1e8));
  ASSERT_EQ(r.status, 422) << r.body;
  EXPECT_EQ(r.json()["field"], "budget.cpu_seconds") << r.body;
  EXPECT_EQ(r.json()["allowed"], "(0, 10] CPU-seconds") << r.body;
  EXPECT_NE(r.json()["detail"].get<std::string>().find("--max-sweep-cpu"), std::string::npos) << r.body;
  expect_nothing_stored(c);
  // At the limit the study is accepted.
  EXPECT_EQ(c.post_json("/v1/studies", study(tiny_point(), 10)).status, 202);
}

TEST(StudyAdmission, TheStartingDesignIsPricedAgainstTheBudget) {
  TempDir dir;
  Daemon d(dir, {"--workers", "0"});
  d.start();
  auto c = d.client();
  nlohmann::json big = tiny_point();
  big["L"] = 2000;
  big["strain"] = 10;
  big["strain_skip"] = 4;
  big["frame"] = false;  // a frame of 3.5e6 disks alone would be over admission's result-size limit
  const Response r = c.post_json("/v1/studies", study(big, 5));
  ASSERT_EQ(r.status, 422) << r.body;
  const nlohmann::json p = r.json();
  EXPECT_EQ(p["field"], "budget.cpu_seconds") << r.body;
  EXPECT_NE(p["detail"].get<std::string>().find("the starting design (3 shear rates x 3 seeds) is estimated"),
            std::string::npos)
      << r.body;
  expect_nothing_stored(c);
  // The allowed range starts at the design's estimate (rounded up): a budget of that much is accepted.
  const std::string allowed = p["allowed"];
  ASSERT_EQ(allowed.front(), '[') << allowed;
  const double least = std::stod(allowed.substr(1));
  EXPECT_GT(least, 5);
  EXPECT_EQ(c.post_json("/v1/studies", study(big, least)).status, 202);
}

// --max-sweep-runs 9 admits the starting design (9 runs) and no run more: the daemon's first planned batch is
// refused, the study ends out_of_reach with the reason, and no run is added.
TEST(StudyAdmission, ARefusedBatchEndsTheStudy) {
  TempDir dir;
  Daemon d(dir, {"--workers", "2", "--max-sweep-runs", "9"});
  d.start();
  auto c = d.client();
  const Response r = c.post_json("/v1/studies", study(tiny_point(), 1e6));
  ASSERT_EQ(r.status, 202) << r.body;
  const std::string id = r.json()["id"];
  nlohmann::json s;
  ASSERT_TRUE(wait_for(
      [&] {
        s = c.get("/v1/studies/" + id).json();
        return s.value("state", "running") != "running";
      },
      180s))
      << s.dump(1);
  EXPECT_EQ(s["state"], "out_of_reach") << s.dump(1);
  const std::string reason = s["reason"];
  EXPECT_NE(reason.find("refused by the daemon's admission limits"), std::string::npos) << reason;
  EXPECT_NE(reason.find("--max-sweep-runs"), std::string::npos) << reason;
  EXPECT_EQ(s["runs"].size(), 9u) << s.dump(1);
  for (const auto& dcs : s["decisions"]) EXPECT_TRUE(dcs["action"] == "start" || dcs["action"] == "stop") << dcs;
  EXPECT_EQ(s["decisions"].back()["state"], "out_of_reach");
  // The study stays ended: no more runs after further planning passes.
  std::this_thread::sleep_for(1500ms);
  EXPECT_EQ(c.get("/v1/studies/" + id).json()["runs"].size(), 9u);
  EXPECT_TRUE(d.alive());
}
