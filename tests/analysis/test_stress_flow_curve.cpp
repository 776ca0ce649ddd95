// The stress flow curve (analysis/stress_flow_curve.h) on small synthetic stress results: levels by imposed
// stress, the Student-t error over the flowing seeds, arrested runs listed with their times, the brackets of
// sigma_y and sigma_a_stress by the critical force's rule (majority of seeds, the longest hold, converged when
// doubling the hold changes no verdict at the ends) and their ratio, the refusals naming the field.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "wetgran/analysis.h"

using namespace wetgran::analysis;
using nlohmann::json;

namespace {

// A finished stress run: held at `stress` from rest, or after a ramp from `start` (10 tau) when start > 0, for
// `hold` tau; arrested at 5 + seed tau into the run unless `arrest_time` says otherwise. Arrest window 10 tau.
json stress_result(double stress, int seed, bool arrested, double rate, double start = -1, double L = 12,
                   double hold = 60, double arrest_time = -1) {
  const double ramp = start > 0 ? 10.0 : 0.0;
  json params = {{"protocol", "stress"}, {"phi", 0.78}, {"eps", 0.05}, {"L", L}, {"seed", seed},
                 {"stress", stress},     {"stress_start", start > 0 ? json(start) : json("none")},
                 {"ramp_time", ramp},    {"time", ramp + hold}, {"arrest_window", 10.0}};
  const double t_a = arrest_time >= 0 ? arrest_time : 5.0 + seed;
  json arrest = {{"arrested", arrested}, {"time", arrested ? json(t_a) : json(nullptr)}, {"stress", nullptr}};
  return {{"status", "ok"}, {"params", params}, {"summary", {{"arrest", arrest}, {"shear_rate_mean", rate}}}};
}

std::vector<StressDigest> digests(const std::vector<json>& results) {
  std::vector<StressDigest> out;
  for (std::size_t i = 0; i < results.size(); ++i) {
    std::string id = "r";
    id += std::to_string(i);
    out.push_back(stress_digest_from_result(results[i], id));
  }
  return out;
}

const PointKey kPoint{0.78, 0.05, 12};

}  // namespace

TEST(StressFlowCurve, LevelsMeanOverFlowingSeedsAndListArrestedRuns) {
  const auto runs = digests({stress_result(0.3, 1, false, 0.10), stress_result(0.3, 2, false, 0.14),
                             stress_result(0.3, 3, false, 0.12), stress_result(0.05, 1, true, 1e-4),
                             stress_result(0.05, 2, true, 2e-4)});
  const StressFlowCurve c = stress_flow_curve(kPoint, runs);
  ASSERT_EQ(c.from_rest.size(), 2u);
  EXPECT_TRUE(c.after_flow.empty());
  const StressLevel& low = c.from_rest[0];
  const StressLevel& high = c.from_rest[1];
  EXPECT_EQ(low.stress, 0.05);
  EXPECT_EQ(low.flowing, 0);
  ASSERT_EQ(low.arrested.size(), 2u);
  EXPECT_EQ(low.arrested[0].seed, 1u);
  EXPECT_EQ(low.arrested[0].time, 6.0);
  EXPECT_EQ(high.flowing, 3);
  EXPECT_NEAR(high.shear_rate.value, 0.12, 1e-15);
  // sd of {0.10, 0.14, 0.12} is 0.02; the error of the mean is 0.02 / sqrt(3) times Student's t for 3 seeds.
  EXPECT_NEAR(high.shear_rate.err, 0.02 / std::sqrt(3.0) * student_t_factor(3), 1e-12);
  EXPECT_GT(student_t_factor(3), 1.2) << "the t factor widens a 3-seed error";
  const json j = to_json(c);
  EXPECT_EQ(j["from_rest"][0]["shear_rate"], nullptr) << "an arrested level has no flowing rate";
  EXPECT_EQ(j["from_rest"][0]["arrested"][1]["id"], "r4");
  EXPECT_EQ(j["sigma_y"]["below"], 0.05);
  EXPECT_EQ(j["sigma_y"]["above"], 0.3);
  EXPECT_EQ(j["sigma_a_stress"]["below"], nullptr);
  EXPECT_EQ(j["ratio"], nullptr) << "one threshold only";
  EXPECT_NE(stress_table(c).find("0 (arrested)"), std::string::npos) << stress_table(c);
}

TEST(StressFlowCurve, BracketsBothThresholdsAndTheirRatio) {
  const auto runs = digests({stress_result(0.05, 1, true, 0), stress_result(0.10, 1, true, 0),
                             stress_result(0.15, 1, false, 0.03), stress_result(0.30, 1, false, 0.1),
                             // after a flowing start: arrested at 0.04, flowing at 0.08 and above
                             stress_result(0.04, 1, true, 0, 0.3), stress_result(0.08, 1, false, 0.01, 0.3),
                             stress_result(0.12, 1, false, 0.02, 0.3),
                             // another point is not mixed in
                             stress_result(0.5, 1, true, 0, -1, 20)});
  const StressFlowCurve c = stress_flow_curve(kPoint, runs);
  EXPECT_EQ(c.from_rest.size(), 4u);
  EXPECT_EQ(c.after_flow.size(), 3u);
  ASSERT_TRUE(c.yield.closed());
  EXPECT_EQ(*c.yield.below, 0.10) << "the highest arrested stress";
  EXPECT_EQ(*c.yield.above, 0.15) << "the lowest flowing stress";
  ASSERT_TRUE(c.arrest.closed());
  EXPECT_EQ(*c.arrest.below, 0.04);
  EXPECT_EQ(*c.arrest.above, 0.08);
  ASSERT_TRUE(c.ratio);
  EXPECT_NEAR(*c.ratio, 0.125 / 0.06, 1e-12);
  EXPECT_TRUE(c.warnings.empty()) << c.warnings.front();
}

TEST(StressFlowCurve, AMixedLevelTakesTheMajorityOfItsSeedsAndSaysSo) {
  // 0.1: one of two seeds arrested (no majority: flowing); 0.2: two of three arrested (arrested); 0.3 flows.
  const auto runs = digests({stress_result(0.1, 1, true, 0), stress_result(0.1, 2, false, 0.02),
                             stress_result(0.2, 1, true, 0), stress_result(0.2, 2, true, 0),
                             stress_result(0.2, 3, false, 0.03), stress_result(0.3, 1, false, 0.05)});
  const StressFlowCurve c = stress_flow_curve(kPoint, runs);
  ASSERT_TRUE(c.yield.above);
  EXPECT_EQ(*c.yield.above, 0.1) << "the lowest flowing level by majority";
  EXPECT_FALSE(c.yield.below) << "0.2 arrests, but above the lowest flowing level";
  bool said = false;
  for (const auto& w : c.warnings) said |= w.find("stress 0.1: 1 of 2 seeds arrested at hold 60 tau") != std::string::npos;
  EXPECT_TRUE(said) << to_json(c).dump(1);
  EXPECT_EQ(c.from_rest[0].flowing, 1);
  EXPECT_FALSE(c.from_rest[0].shear_rate.has_err()) << "one flowing seed has no error";
}

TEST(StressFlowCurve, ThresholdsConvergeWhenDoublingTheHoldChangesNoVerdictAtTheEnds) {
  // After a flowing start (ramp 10 tau, then hold 60): 0.04 arrests early, 0.06 flows at hold 60.
  std::vector<json> results = {stress_result(0.04, 1, true, 0, 0.3), stress_result(0.04, 2, true, 0, 0.3),
                               stress_result(0.06, 1, false, 0.01, 0.3), stress_result(0.06, 2, false, 0.012, 0.3)};
  StressFlowCurve c = stress_flow_curve(kPoint, digests(results));
  ASSERT_TRUE(c.arrest.closed());
  EXPECT_EQ(*c.arrest.below, 0.04);
  EXPECT_EQ(*c.arrest.above, 0.06);
  EXPECT_EQ(*c.arrest.hold, 60.0);
  EXPECT_TRUE(c.arrest.converged) << "arrested in the ramp (6 and 7 tau into the run): known by hold 30";
  EXPECT_NEAR(*c.arrest.value, 0.05, 1e-15);
  EXPECT_NEAR(*c.arrest.err, 0.01, 1e-15) << "both seeds' own value is 0.05: the half-width alone";
  ASSERT_EQ(c.arrest.trajectories.size(), 4u);
  EXPECT_EQ(c.arrest.trajectories[2].verdict, "flowing");
  EXPECT_EQ(c.arrest.trajectories[2].run, "r2");

  // Seed 1 at 0.06 extended to hold 120 arrests at 90 tau into the hold (100 into the run): its verdict at 60
  // is still flowing, at 120 arrested. The hold is now 120 and seed 2 at 0.06, not extended, is unknown there.
  results.push_back(stress_result(0.06, 1, true, 0, 0.3, 12, 120, 100));
  c = stress_flow_curve(kPoint, digests(results));
  EXPECT_EQ(*c.arrest.hold, 120.0);
  EXPECT_FALSE(c.arrest.above) << "0.06's seed 2 has no verdict at 120 yet";
  EXPECT_FALSE(c.arrest.converged);
  ASSERT_EQ(c.after_flow.size(), 2u);
  EXPECT_EQ(c.after_flow[1].arrested.size(), 1u) << "a trajectory counts once, by its longest run";
  EXPECT_EQ(c.after_flow[1].arrested[0].id, "r4");
  EXPECT_EQ(c.after_flow[1].flowing, 1);
  bool unknown_said = false;
  for (const auto& w : c.warnings) unknown_said |= w.find("stress 0.06 seed 2 flowed to hold 60 tau only") != std::string::npos;
  EXPECT_TRUE(unknown_said) << to_json(c).dump(1);

  // Seed 2 extended too, still flowing at 120: one of two arrested, 0.06 flows by majority; seed 1's verdict
  // changed from hold 60 to 120, so the bracket has not converged.
  results.push_back(stress_result(0.06, 2, false, 0.011, 0.3, 12, 120));
  c = stress_flow_curve(kPoint, digests(results));
  ASSERT_TRUE(c.arrest.closed());
  EXPECT_EQ(*c.arrest.above, 0.06);
  EXPECT_FALSE(c.arrest.converged);
  ASSERT_EQ(c.arrest.changed.size(), 1u);
  EXPECT_EQ(c.arrest.changed[0], "stress 0.06 seed 1");
  bool not_converged_said = false;
  for (const auto& w : c.warnings) not_converged_said |= w.find("sigma_a_stress has not converged") != std::string::npos;
  EXPECT_TRUE(not_converged_said) << to_json(c).dump(1);

  // A flowing level above, held to 120 from the start, does not move the ends: still not converged.
  results.push_back(stress_result(0.08, 1, false, 0.02, 0.3, 12, 120));
  EXPECT_FALSE(stress_flow_curve(kPoint, digests(results)).arrest.converged);
  // Seed 2 extended to 240 and a third seed run to 240 flow there, seed 1 stays arrested: 0.06 flows by
  // majority, and with 0.04 run to 240 as well no end's verdict changes from hold 120 to 240.
  results.push_back(stress_result(0.06, 2, false, 0.011, 0.3, 12, 240));
  results.push_back(stress_result(0.06, 3, false, 0.012, 0.3, 12, 240));
  results.push_back(stress_result(0.04, 1, true, 0, 0.3, 12, 240));
  results.push_back(stress_result(0.04, 2, true, 0, 0.3, 12, 240));
  c = stress_flow_curve(kPoint, digests(results));
  EXPECT_EQ(*c.arrest.hold, 240.0);
  ASSERT_TRUE(c.arrest.closed()) << to_json(c).dump(1);
  EXPECT_EQ(*c.arrest.above, 0.06);
  EXPECT_TRUE(c.arrest.converged) << to_json(c).dump(1);
  EXPECT_TRUE(c.arrest.changed.empty());
}

TEST(StressFlowCurve, RefusalsNameTheField) {
  const auto field_of = [](const json& r) -> std::string {
    try {
      stress_digest_from_result(r, "x");
    } catch (const wetgran::ValidationError& e) {
      return e.field();
    }
    return "(accepted)";
  };
  json ok = stress_result(0.1, 1, false, 0.01);
  EXPECT_EQ(field_of(ok), "(accepted)");
  json shear = ok;
  shear["params"]["protocol"] = "shear";
  EXPECT_EQ(field_of(shear), "params.protocol");
  json failed = ok;
  failed["status"] = "failed";
  EXPECT_EQ(field_of(failed), "status");
  json no_rate = ok;
  no_rate["summary"].erase("shear_rate_mean");
  EXPECT_EQ(field_of(no_rate), "summary.shear_rate_mean");
  json no_time = stress_result(0.1, 1, true, 0);
  no_time["summary"]["arrest"]["time"] = nullptr;
  EXPECT_EQ(field_of(no_time), "summary.arrest.time");
}

TEST(StressFlowCurve, TheDocumentReadsBackThroughItsTableAndErrorsNameThePath) {
  const auto runs = digests({stress_result(0.05, 1, true, 0), stress_result(0.30, 1, false, 0.1),
                             stress_result(0.30, 2, false, 0.12), stress_result(0.04, 1, true, 0, 0.3),
                             stress_result(0.08, 1, false, 0.01, 0.3)});
  StressFlowCurve c = stress_flow_curve(kPoint, runs);
  c.shear_fit = json{{"sigma_a", 0.01}, {"sigma_a_err", 0.002}};
  const json j = to_json(c);
  const StressFlowCurve back = stress_flow_curve_from_json(j);
  EXPECT_EQ(to_json(back), j);
  EXPECT_EQ(back.key.L, 12.0);
  ASSERT_EQ(back.from_rest.size(), 2u);
  EXPECT_EQ(back.from_rest[1].flowing, 2);
  EXPECT_TRUE(back.from_rest[1].shear_rate.has_err()) << "the estimate's count is the flowing runs";
  EXPECT_EQ(back.from_rest[0].arrested.at(0).seed, 1u);
  EXPECT_EQ(*back.arrest.below, 0.04);
  EXPECT_EQ((*back.shear_fit)["sigma_a"], 0.01);
  const auto refusal = [](const json& d) -> std::string {
    try {
      stress_flow_curve_from_json(d);
    } catch (const wetgran::ValidationError& e) {
      return e.field();
    }
    return "(accepted)";
  };
  json bad = j;
  bad["from_rest"][1]["arrested"] = json::array({{{"id", "r"}, {"seed", "one"}, {"time", 1.0}}});
  EXPECT_EQ(refusal(bad), "from_rest[1].arrested[0].seed");
  bad = j;
  bad["sigma_y"]["below"] = "low";
  EXPECT_EQ(refusal(bad), "sigma_y.below");
  bad = j;
  bad.erase("L");
  EXPECT_EQ(refusal(bad), "L");
  bad = j;
  bad["shear_fit"] = 3;
  EXPECT_EQ(refusal(bad), "shear_fit");
}
