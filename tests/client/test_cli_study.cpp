// wgclient study create --wait, status and cancel as a user runs them, against a real daemon: a tiny study
// with a loose target ends met (exit 0), status prints its state, cancelling an ended study is the server's
// 409 (exit 1), and a mistyped option is a usage error (exit 2) naming the nearest option.
#include <gtest/gtest.h>

#include <cstdio>

#include "cli_harness.h"
#include "wetgran/run/run_cost.h"
#include "wetgran/run/run_spec.h"

using wgtest::cat;
using wgtest::has;
using wgtest::run_cli;
using wgtest::trim;

namespace {

// Tiny runs (L 8, strain 1) at three rates, every snapshot accepted (threshold 1000), as
// tests/server/test_studies.cpp makes a study that is met.
const std::vector<std::string> kStudy = {"--phi", "0.7", "--eps", "0.05", "--L", "8", "--strain", "1", "--strain-skip", "0.5",
                                         "--snapshots", "5", "--shear-rates", "0.05,0.1,0.2", "--seeds-per-rate", "3",
                                         "--threshold", "1000", "--budget-cpu", "1000"};

class CliStudy : public ::testing::Test {
 protected:
  wgtest::TempDir dir;
  std::unique_ptr<wgtest::Daemon> daemon;
  void SetUp() override { daemon = std::make_unique<wgtest::Daemon>(dir); }
  wgtest::CliResult cli(const std::vector<std::string>& args, int timeout = 60) {
    return run_cli(cat({"--server", daemon->url()}, args), {}, timeout);
  }
};

std::string first_line_of(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace

TEST_F(CliStudy, CreateWaitIsMetThenStatusAndCancel) {
  const auto r = cli(cat({"study", "create", "--target-abs-err", "10", "--wait"}, kStudy), 240);
  ASSERT_EQ(r.code, 0) << r.all() << daemon->log();
  const std::string id = first_line_of(r.out);
  ASSERT_FALSE(id.empty()) << r.all();
  // the final line on stdout: "<id> met  sigma_a ..."
  EXPECT_TRUE(has(r.out, id + " met  sigma_a ")) << r.all();
  EXPECT_TRUE(has(r.err, "study " + id + ": 9 starting runs")) << r.all();

  const auto st = cli({"study", "status", id});
  EXPECT_EQ(st.code, 0) << st.all();
  EXPECT_EQ(first_line_of(st.out).rfind(id + " met  sigma_a ", 0), 0u) << st.all();
  const auto js = cli({"--json", "study", "status", id});
  ASSERT_EQ(js.code, 0) << js.all();
  EXPECT_EQ(js.json()["state"], "met");
  EXPECT_FALSE(js.json()["history"].empty());

  // an ended study cannot be cancelled: the server's 409, exit 1 with the problem on stderr
  const auto c = cli({"study", "cancel", id});
  EXPECT_EQ(c.code, 1) << c.all();
  EXPECT_TRUE(has(c.err, "409")) << c.all();
  EXPECT_EQ(cli({"--json", "study", "status", id}).json()["state"], "met");
}

namespace {

// The starting design's estimated CPU time (the cost model, wetgran/run/run_cost.h): the smallest budget the daemon
// admits the study of kStudy with.
double design_cpu_seconds() {
  double sum = 0;
  for (double rate : {0.05, 0.1, 0.2})
    for (int seed = 1; seed <= 3; ++seed)
      sum += wetgran::estimate_cost(
                 wetgran::run_spec_from_json({{"phi", 0.7}, {"eps", 0.05}, {"L", 8}, {"strain", 1},
                                              {"strain_skip", 0.5}, {"snapshots", 5}, {"shear_rate", rate},
                                              {"seed", seed}}))
                 .cpu_seconds;
  return sum;
}

}  // namespace

TEST_F(CliStudy, StatusOfAnEndedUnmetStudyExitsOne) {
  // the smallest budget and a tight target: the study ends unmet on its budget (budget_spent, or out_of_reach
  // when the runs took less than their estimate), and status says so with exit 1
  auto args = cat({"study", "create", "--target-rel-err", "0.0001", "--wait"}, kStudy);
  char budget[32];
  std::snprintf(budget, sizeof budget, "%.17g", design_cpu_seconds() * (1 + 1e-9));
  args.back() = budget;  // --budget-cpu
  const auto r = cli(args, 240);
  EXPECT_EQ(r.code, 1) << r.all();
  const std::string id = first_line_of(r.out);
  const auto st = cli({"study", "status", id});
  EXPECT_EQ(st.code, 1) << st.all();
  const std::string line = first_line_of(st.out);
  EXPECT_TRUE(line.rfind(id + " budget_spent", 0) == 0 || line.rfind(id + " out_of_reach", 0) == 0) << st.all();
}

TEST_F(CliStudy, CancelOfARunningStudyExitsZero) {
  auto args = cat({"study", "create", "--target-rel-err", "0.0001"}, kStudy);
  args.back() = "1000000";
  const auto r = cli(args);
  ASSERT_EQ(r.code, 0) << r.all();
  const std::string id = trim(r.out);
  const auto c = cli({"study", "cancel", id});
  EXPECT_EQ(c.code, 0) << c.all();
  EXPECT_TRUE(has(c.out, id + " cancelled: ")) << c.all();
  const auto st = cli({"study", "status", id});
  EXPECT_EQ(st.code, 1) << st.all();
  EXPECT_EQ(first_line_of(st.out).rfind(id + " cancelled", 0), 0u) << st.all();
}

TEST_F(CliStudy, MistypedOptionIsAUsageErrorNamingTheNearest) {
  const auto r = cli(cat({"study", "create", "--target-rel-er", "0.1"}, kStudy));
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_TRUE(has(r.err, "--target-rel-er")) << r.all();
  EXPECT_TRUE(has(r.err, "did you mean --target-rel-err?")) << r.all();
  const auto s = cli({"study", "stauts", "x"});  // a mistyped subcommand is named (no nearest one is offered)
  EXPECT_EQ(s.code, 2) << s.all();
  EXPECT_TRUE(has(s.err, "stauts")) << s.all();
  // both targets, or none: a usage error too
  const auto both = cli(cat({"study", "create", "--target-rel-err", "0.1", "--target-abs-err", "1"}, kStudy));
  EXPECT_EQ(both.code, 2) << both.all();
  EXPECT_TRUE(has(both.err, "one of --target-rel-err, --target-abs-err")) << both.all();
}
