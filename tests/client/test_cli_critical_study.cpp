// wgclient study create --kind critical-force as a user runs it, against a real daemon: a tiny study with a
// loose target ends met (exit 0) and prints its bracket, F_c and survival table; status and list print the
// same line; the sigma_a study's options are refused with --kind critical-force (usage error, exit 2).
#include <gtest/gtest.h>

#include "cli_harness.h"

using wgtest::cat;
using wgtest::has;
using wgtest::run_cli;

namespace {

// Tiny cosine runs (L 8, holds of 40 tau) and a target the starting bracket [F, 3F] meets, as
// tests/server/test_critical_studies.cpp makes a study that is met.
const std::vector<std::string> kCriticalStudy = {
    "--kind", "critical-force", "--phi", "0.8", "--eps", "0.05", "--L", "8", "--snapshots", "5",
    "--arrest-window", "20", "--target-width", "1", "--seeds", "2", "--ramp-force-start", "0.2",
    "--ramp-time", "100", "--hold-time", "40", "--hold-ramp-time", "20", "--budget-cpu", "1000"};

class CliCriticalStudy : public ::testing::Test {
 protected:
  wgtest::TempDir dir;
  std::unique_ptr<wgtest::Daemon> daemon;
  void SetUp() override { daemon = std::make_unique<wgtest::Daemon>(dir); }
  wgtest::CliResult cli(const std::vector<std::string>& args, int timeout = 60) {
    return run_cli(cat({"--server", daemon->url()}, args), {}, timeout);
  }
};

std::string first_line(const std::string& text) { return text.substr(0, text.find('\n')); }

}  // namespace

TEST_F(CliCriticalStudy, CreateWaitIsMetWithBracketAndSurvival) {
  const auto r = cli(cat({"study", "create", "--wait"}, kCriticalStudy), 120);
  ASSERT_EQ(r.code, 0) << r.all() << daemon->log();
  const std::string id = first_line(r.out);
  ASSERT_FALSE(id.empty()) << r.all();
  EXPECT_TRUE(has(r.out, id + " met  F_c ")) << r.all();
  EXPECT_TRUE(has(r.out, "bracket [")) << r.all();
  EXPECT_TRUE(has(r.out, "\n  F ")) << r.all();  // a survival row
  EXPECT_TRUE(has(r.out, " runs  flowing ")) << r.all();

  const auto js = cli({"--json", "study", "status", id});
  ASSERT_EQ(js.code, 0) << js.all();
  const auto s = js.json();
  EXPECT_EQ(s["kind"], "critical_force");
  EXPECT_EQ(s["request"]["design"]["hold_time"], 40);
  const auto st = cli({"study", "status", id});
  EXPECT_EQ(st.code, 0) << st.all();
  EXPECT_EQ(first_line(st.out).rfind(id + " met  F_c ", 0), 0u) << st.all();

  const auto list = cli({"study", "list"});
  ASSERT_EQ(list.code, 0) << list.all();
  EXPECT_EQ(first_line(list.out).rfind(id + " met  F_c ", 0), 0u) << list.all();
}

TEST_F(CliCriticalStudy, SigmaAOptionsAreAUsageError) {
  const auto r = cli(cat({"study", "create", "--target-rel-err", "0.1"}, kCriticalStudy));
  EXPECT_EQ(r.code, 2) << r.all();
  EXPECT_TRUE(has(r.err, "--target-width")) << r.all();
  const auto k = cli({"study", "create", "--kind", "critical", "--budget-cpu", "10"});
  EXPECT_EQ(k.code, 2) << k.all();
  EXPECT_TRUE(has(k.err, "critical-force")) << k.all();
}
