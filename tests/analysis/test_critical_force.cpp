// The critical-force analysis of cosine runs: cosine_digest_from_result on result JSON built here, the
// rules of critical_force (which runs measure F_c, the slowest ramp, the warnings), nu_cosine and the ratio
// with their errors against values worked out here, and the JSON of both types.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "synthetic.h"
#include "synthetic_cosine.h"
#include "wetgran/analysis.h"
#include "wetgran/run/run_spec.h"

namespace wa = wetgran::analysis;
using nlohmann::json;

namespace {

wa::CosineDigest digest_of(const synth::CosineRun& r, const std::string& id = "run") {
  return wa::cosine_digest_from_result(synth::cosine_result(r), id);
}

std::vector<wa::CosineDigest> digests_of(const std::vector<synth::CosineRun>& runs) {
  std::vector<wa::CosineDigest> out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    std::string id = "r";  // appended piece by piece: GCC 12 warns (-Wrestrict) on "r" + std::to_string(i)
    id += std::to_string(i);
    out.push_back(digest_of(runs[i], id));
  }
  return out;
}

bool has_warning(const wa::CriticalForce& c, const std::string& part) {
  for (const auto& w : c.warnings)
    if (w.find(part) != std::string::npos) return true;
  return false;
}

std::string all_warnings(const wa::CriticalForce& c) {
  std::string s;
  for (const auto& w : c.warnings) s += w + "\n";
  return s;
}

// The field a ValidationError names, or "" when none is thrown.
template <class F>
std::string field_of_error(F&& f) {
  try {
    f();
  } catch (const wetgran::ValidationError& e) {
    return e.field();
  }
  return "";
}

}  // namespace

TEST(CosineDigest, ReadsParametersFlowAndArrest) {
  synth::CosineRun r = synth::ramp_run(7, 0.4, 0.1, 600, 0.25);
  r.V_mean = 0.003;
  r.nu_flow = 1.25;
  r.rupture_rate = 2.5;
  const auto d = digest_of(r, "f.json");
  EXPECT_EQ(d.id, "f.json");
  EXPECT_TRUE(d.ok());
  EXPECT_DOUBLE_EQ(d.phi, 0.78);
  EXPECT_DOUBLE_EQ(d.eps, 0.05);
  EXPECT_DOUBLE_EQ(d.L, 18);
  EXPECT_EQ(d.seed, 7u);
  EXPECT_EQ(d.N, 256);
  EXPECT_DOUBLE_EQ(d.n_a, 256 / 324.0);
  EXPECT_DOUBLE_EQ(d.cpu_seconds, 20);
  EXPECT_DOUBLE_EQ(d.force_amplitude, 0.1);
  EXPECT_DOUBLE_EQ(d.force_start, 0.4);
  EXPECT_DOUBLE_EQ(d.ramp_time, 600);
  EXPECT_DOUBLE_EQ(d.time, 600);
  EXPECT_DOUBLE_EQ(d.V_mean, 0.003);
  EXPECT_DOUBLE_EQ(d.nu_flow, 1.25);
  EXPECT_DOUBLE_EQ(d.rupture_rate, 2.5);
  EXPECT_TRUE(d.arrested);
  EXPECT_DOUBLE_EQ(d.arrest_time, 300);
  EXPECT_DOUBLE_EQ(d.arrest_force, 0.25);
  EXPECT_TRUE(d.decreasing_ramp());
  EXPECT_DOUBLE_EQ(d.ramp_rate(), 0.3 / 600);
}

TEST(CosineDigest, FixedForceHasNoForceStartAndANullFlowIsNaN) {
  synth::CosineRun r;
  r.nu_flow.reset();
  auto d = digest_of(r);
  EXPECT_TRUE(std::isnan(d.force_start));
  EXPECT_TRUE(std::isnan(d.nu_flow));
  EXPECT_FALSE(d.arrested);
  EXPECT_TRUE(std::isnan(d.arrest_time));
  EXPECT_FALSE(d.decreasing_ramp());
  // "none", null and absent all mean no ramp.
  json j = synth::cosine_result(r);
  j["params"]["force_start"] = nullptr;
  EXPECT_TRUE(std::isnan(wa::cosine_digest_from_result(j, "x").force_start));
  j["params"].erase("force_start");
  EXPECT_TRUE(std::isnan(wa::cosine_digest_from_result(j, "x").force_start));
}

TEST(CosineDigest, FailedRunKeepsStatusAndParametersWithoutSummary) {
  synth::CosineRun r = synth::ramp_run(2, 0.4, 0.1, 600, 0.25);
  r.status = "failed";
  const json j = synth::cosine_result(r);
  ASSERT_FALSE(j.contains("summary"));
  const auto d = wa::cosine_digest_from_result(j, "bad");
  EXPECT_EQ(d.status, "failed");
  EXPECT_FALSE(d.ok());
  EXPECT_NE(d.error.find("overlap"), std::string::npos);
  EXPECT_DOUBLE_EQ(d.force_start, 0.4);
  EXPECT_FALSE(d.arrested);
}

TEST(CosineDigest, ErrorsNameTheJsonPath) {
  const json good = synth::cosine_result(synth::ramp_run(1, 0.4, 0.1, 600, 0.25));
  const auto field_without = [&](const std::string& parent, const std::string& key) {
    json j = good;
    json* p = &j;
    if (!parent.empty())
      for (std::size_t start = 0, dot; start <= parent.size(); start = dot + 1) {
        dot = parent.find('.', start);
        if (dot == std::string::npos) dot = parent.size();
        p = &(*p)[parent.substr(start, dot - start)];
      }
    p->erase(key);
    return field_of_error([&] { wa::cosine_digest_from_result(j, "x"); });
  };
  EXPECT_EQ(field_without("params", "force_amplitude"), "params.force_amplitude");
  EXPECT_EQ(field_without("params", "ramp_time"), "params.ramp_time");
  EXPECT_EQ(field_without("params", "force_start"), "params.force_start") << "a ramp needs its start";
  EXPECT_EQ(field_without("summary", "V_mean"), "summary.V_mean");
  EXPECT_EQ(field_without("summary", "rupture_rate"), "summary.rupture_rate");
  EXPECT_EQ(field_without("summary.arrest", "force"), "summary.arrest.force");
  EXPECT_EQ(field_without("summary.arrest", "arrested"), "summary.arrest.arrested");
  EXPECT_EQ(field_without("", "N"), "N");

  json j = good;
  j["summary"]["arrest"]["force"] = nullptr;
  EXPECT_EQ(field_of_error([&] { wa::cosine_digest_from_result(j, "x"); }), "summary.arrest.force")
      << "an arrested run has an arrest force";
  j = good;
  j["summary"]["arrest"]["time"] = "soon";
  EXPECT_EQ(field_of_error([&] { wa::cosine_digest_from_result(j, "x"); }), "summary.arrest.time");
  j = good;
  j["params"]["protocol"] = "shear";
  EXPECT_EQ(field_of_error([&] { wa::cosine_digest_from_result(j, "x"); }), "params.protocol");
}

TEST(CosineDigest, JsonRoundTripIsExact) {
  synth::CosineRun fixed;
  fixed.nu_flow.reset();
  synth::CosineRun failed = synth::ramp_run(3, 0.4, 0.1, 600, 0.2);
  failed.status = "failed";
  synth::CosineRun ramp = synth::ramp_run(4, 0.4, 0.1, 700, 0.1 + 1.0 / 7.0);  // t_a, F_a not short decimals
  for (const auto& r : {fixed, failed, ramp}) {
    const json once = wa::to_json(digest_of(r));
    const json twice = wa::to_json(wa::cosine_digest_from_json(once));
    EXPECT_EQ(once.dump(), twice.dump());
  }
  json bad = wa::to_json(digest_of(ramp));
  bad["arrest_force"] = "high";
  EXPECT_EQ(field_of_error([&] { wa::cosine_digest_from_json(bad); }), "arrest_force");
}

TEST(CosineDigest, ShearDigestRefusesCosineRunsNamingTheProtocol) {
  const json cosine = synth::cosine_result(synth::CosineRun{});
  try {
    wa::digest_run(cosine, {}, "c");
    FAIL() << "digest_run took a cosine run";
  } catch (const wetgran::ValidationError& e) {
    EXPECT_EQ(e.field(), "params.protocol");
    EXPECT_STREQ(e.what(), "params.protocol: cosine runs are analysed by the critical-force analysis");
  }
  EXPECT_EQ(field_of_error([&] { wa::snapshot_verdicts(cosine, {}); }), "params.protocol");
  EXPECT_TRUE(wa::is_cosine_result(cosine));

  // A shear result with or without params.protocol is digested alike; the echo's protocol is not an option
  // that splits the runs' engine options.
  synth::RunParams p;
  const auto snap = synth::snapshot(4, synth::ideal_profile(p.shear_rate, p.L), {1, 0.1, 0.1, 1});
  json old = synth::result(p, {snap});
  json now = old;
  now["params"]["protocol"] = "shear";
  EXPECT_FALSE(wa::is_cosine_result(now));
  EXPECT_EQ(wa::to_json(wa::digest_run(old, {}, "a")).dump(), wa::to_json(wa::digest_run(now, {}, "a")).dump());
  now["params"]["protocol"] = "spiral";
  EXPECT_EQ(field_of_error([&] { wa::digest_run(now, {}, "a"); }), "params.protocol");
}

TEST(CriticalForce, TwoSeedsGiveMeanAndStandardError) {
  const auto runs = digests_of({synth::ramp_run(1, 0.4, 0.1, 3000, 0.30), synth::ramp_run(2, 0.4, 0.1, 3000, 0.34)});
  const auto c = wa::critical_force(runs);
  // Mean 0.32, standard error sd/sqrt(2) = |a - b| / 2 = 0.02.
  EXPECT_NEAR(c.F_c, 0.32, 1e-15);
  EXPECT_NEAR(c.F_c_err, 0.02, 1e-15);
  EXPECT_EQ(c.runs_used, 2);
  ASSERT_EQ(c.ramps.size(), 1u);
  EXPECT_DOUBLE_EQ(c.ramps[0].rate, 0.3 / 3000);
  EXPECT_EQ(c.ramps[0].runs, 2);
  EXPECT_EQ(c.ramps[0].arrested, 2);
  EXPECT_EQ(c.run_ids, (std::vector<std::string>{"r0", "r1"}));
  // Ramps only: the ramp reading, labelled and said to be a quick estimate.
  EXPECT_EQ(c.reading, wa::Reading::Ramp);
  EXPECT_NEAR(c.F_c_ramp, 0.32, 1e-15);
  EXPECT_NEAR(c.F_c_ramp_err, 0.02, 1e-15);
  EXPECT_DOUBLE_EQ(c.F_c_ramp_rate, 0.3 / 3000);
  ASSERT_EQ(c.warnings.size(), 1u) << all_warnings(c);
  EXPECT_TRUE(has_warning(c, "F_c is the ramp reading")) << all_warnings(c);
}

TEST(CriticalForce, RunsThatNeverFlowedOrNeverArrestedAreCountedAndWarnedNotUsed) {
  synth::CosineRun never_flowed = synth::ramp_run(3, 0.4, 0.1, 3000, 0.4);  // arrested at t = 0
  ASSERT_EQ(never_flowed.arrest_time, 0);
  synth::CosineRun still_flowing = synth::ramp_run(4, 0.4, 0.1, 3000, 0.2);
  still_flowing.arrested = false;
  const auto runs = digests_of({synth::ramp_run(1, 0.4, 0.1, 3000, 0.30), synth::ramp_run(2, 0.4, 0.1, 3000, 0.34),
                                never_flowed, still_flowing});
  const auto c = wa::critical_force(runs);
  EXPECT_NEAR(c.F_c, 0.32, 1e-15) << "the two runs that did not arrest after flowing are not averaged";
  EXPECT_EQ(c.runs_used, 2);
  ASSERT_EQ(c.ramps.size(), 1u);
  EXPECT_EQ(c.ramps[0].runs, 4);
  EXPECT_EQ(c.ramps[0].arrested, 2);
  EXPECT_EQ(c.ramps[0].never_flowed, 1);
  EXPECT_EQ(c.ramps[0].not_arrested, 1);
  EXPECT_TRUE(has_warning(c, "1 run never flowed")) << all_warnings(c);
  EXPECT_TRUE(has_warning(c, "1 run did not arrest")) << all_warnings(c);
}

TEST(CriticalForce, TheSlowestRampWithAnArrestedRunGivesFc) {
  // Slowest rate 0.3/6000: its only run never arrested, so the next slowest (0.3/3000) decides; the fast
  // one (0.3/300) arrests lower (the flow lags the falling force) and agrees within its errors here.
  synth::CosineRun slow = synth::ramp_run(9, 0.4, 0.1, 6000, 0.2);
  slow.arrested = false;
  const auto runs = digests_of({synth::ramp_run(1, 0.4, 0.1, 300, 0.28), synth::ramp_run(2, 0.4, 0.1, 300, 0.36),
                                synth::ramp_run(1, 0.4, 0.1, 3000, 0.31), synth::ramp_run(2, 0.4, 0.1, 3000, 0.33),
                                slow});
  const auto c = wa::critical_force(runs);
  ASSERT_EQ(c.ramps.size(), 3u);
  EXPECT_LT(c.ramps[0].rate, c.ramps[1].rate) << "slowest first";
  EXPECT_LT(c.ramps[1].rate, c.ramps[2].rate);
  EXPECT_EQ(c.ramps[0].arrested, 0);
  EXPECT_TRUE(std::isnan(c.ramps[0].F_c));
  EXPECT_NEAR(c.F_c, 0.32, 1e-15);
  EXPECT_NEAR(c.F_c_err, 0.01, 1e-15);
  EXPECT_NEAR(c.ramps[2].F_c, 0.32, 1e-15);
  EXPECT_NEAR(c.ramps[2].F_c_err, 0.04, 1e-15);
  EXPECT_EQ(c.run_ids, (std::vector<std::string>{"r2", "r3"}));
  EXPECT_FALSE(has_warning(c, "disagree")) << all_warnings(c);
}

TEST(CriticalForce, TwoDisagreeingRampRatesWarn) {
  // 0.32 +- 0.01 against 0.25 +- 0.01: 0.07 > 2 sqrt(2) 0.01 = 0.028.
  auto runs = digests_of({synth::ramp_run(1, 0.4, 0.1, 300, 0.24), synth::ramp_run(2, 0.4, 0.1, 300, 0.26),
                          synth::ramp_run(1, 0.4, 0.1, 3000, 0.31), synth::ramp_run(2, 0.4, 0.1, 3000, 0.33)});
  auto c = wa::critical_force(runs);
  EXPECT_NEAR(c.F_c, 0.32, 1e-15) << "still the slowest rate's";
  EXPECT_TRUE(has_warning(c, "disagree")) << all_warnings(c);
  // 0.32 +- 0.01 against 0.30 +- 0.01: 0.02 < 0.028, no warning.
  runs = digests_of({synth::ramp_run(1, 0.4, 0.1, 300, 0.29), synth::ramp_run(2, 0.4, 0.1, 300, 0.31),
                     synth::ramp_run(1, 0.4, 0.1, 3000, 0.31), synth::ramp_run(2, 0.4, 0.1, 3000, 0.33)});
  c = wa::critical_force(runs);
  EXPECT_FALSE(has_warning(c, "disagree")) << all_warnings(c);
}

TEST(CriticalForce, NuCosineTheoryAndRatioWithTheirErrors) {
  const auto runs = digests_of({synth::ramp_run(1, 0.4, 0.1, 3000, 0.30), synth::ramp_run(2, 0.4, 0.1, 3000, 0.34)});
  const auto c = wa::critical_force(runs, wa::ShearNu{1.6, 0.08});
  // nu_cosine = F_c L / (8 eps) = 0.32 * 18 / 0.4 = 14.4, error 0.02 * 18 / 0.4 = 0.9.
  EXPECT_NEAR(c.nu_cosine, 14.4, 1e-12);
  EXPECT_NEAR(c.nu_cosine_err, 0.9, 1e-12);
  // nu(0.78, 0.05) = -0.2 sqrt(0.78 / 0.06) ln(0.2 / 3), 10 % from B_err / B.
  const double nu = -0.2 * std::sqrt(0.78 / 0.06) * std::log(0.2 / 3);
  EXPECT_NEAR(c.nu_theory, nu, 1e-12);
  EXPECT_NEAR(c.nu_theory_err, 0.1 * nu, 1e-12);
  EXPECT_DOUBLE_EQ(c.nu_shear, 1.6);
  EXPECT_DOUBLE_EQ(c.nu_shear_err, 0.08);
  // ratio 14.4 / 1.6 = 9 with relative errors 0.9/14.4 = 1/16 and 0.08/1.6 = 1/20 in quadrature.
  EXPECT_NEAR(c.ratio, 9, 1e-12);
  EXPECT_NEAR(c.ratio_err, 9 * std::sqrt(1.0 / 256 + 1.0 / 400), 1e-12);

  const auto without = wa::critical_force(runs);
  EXPECT_TRUE(std::isnan(without.nu_shear));
  EXPECT_TRUE(std::isnan(without.ratio));
  EXPECT_TRUE(std::isnan(without.ratio_err));
}

TEST(CriticalForce, OneRunHasNoErrorAndSaysSo) {
  const auto runs = digests_of({synth::ramp_run(1, 0.4, 0.1, 3000, 0.30)});
  const auto c = wa::critical_force(runs, wa::ShearNu{1.6, 0.08});
  EXPECT_DOUBLE_EQ(c.F_c, 0.30);
  EXPECT_TRUE(std::isnan(c.F_c_err));
  EXPECT_TRUE(std::isnan(c.nu_cosine_err));
  EXPECT_TRUE(std::isfinite(c.ratio));
  EXPECT_TRUE(std::isnan(c.ratio_err));
  EXPECT_TRUE(has_warning(c, "one run")) << all_warnings(c);
  const json j = wa::to_json(c);
  EXPECT_TRUE(j["F_c_err"].is_null());
  EXPECT_TRUE(j["ratio_err"].is_null());
}

TEST(CriticalForce, FailedIncreasingAndFixedForceRunsAreKeptApart) {
  synth::CosineRun failed = synth::ramp_run(5, 0.4, 0.1, 3000, 0.3);
  failed.status = "failed";
  synth::CosineRun up = synth::ramp_run(6, 0.1, 0.4, 3000, 0.3);  // increasing: not a measurement
  synth::CosineRun fixed1, fixed2, fixed3;
  fixed1.force_amplitude = fixed2.force_amplitude = 0.5;
  fixed1.V_mean = 0.10;
  fixed2.V_mean = 0.14;
  fixed2.seed = 2;
  fixed3.force_amplitude = 0.2;
  fixed3.V_mean = 0;
  fixed3.arrested = true;
  fixed3.arrest_time = 15;
  fixed3.arrest_force = 0.2;
  const auto runs = digests_of({synth::ramp_run(1, 0.4, 0.1, 3000, 0.30), synth::ramp_run(2, 0.4, 0.1, 3000, 0.34),
                                failed, up, fixed1, fixed2, fixed3});
  const auto c = wa::critical_force(runs);
  EXPECT_NEAR(c.F_c, 0.32, 1e-15);
  EXPECT_EQ(c.runs.total, 7);
  EXPECT_EQ(c.runs.ok, 6);
  EXPECT_EQ(c.runs.failed, 1);
  EXPECT_EQ(c.runs.ramp, 2);
  EXPECT_EQ(c.runs.unused, 1);
  EXPECT_EQ(c.runs.fixed_force, 3);
  EXPECT_TRUE(has_warning(c, "1 run did not finish")) << all_warnings(c);
  EXPECT_TRUE(has_warning(c, "have a ramp that does not decrease")) << all_warnings(c);
  ASSERT_EQ(c.fixed_force.size(), 2u);
  EXPECT_DOUBLE_EQ(c.fixed_force[0].force, 0.2);
  EXPECT_EQ(c.fixed_force[0].runs, 1);
  EXPECT_EQ(c.fixed_force[0].arrested, 1);
  EXPECT_TRUE(std::isnan(c.fixed_force[0].V_mean_err));
  EXPECT_DOUBLE_EQ(c.fixed_force[1].force, 0.5);
  EXPECT_EQ(c.fixed_force[1].runs, 2);
  EXPECT_EQ(c.fixed_force[1].arrested, 0);
  EXPECT_NEAR(c.fixed_force[1].V_mean, 0.12, 1e-15);
  EXPECT_NEAR(c.fixed_force[1].V_mean_err, 0.02, 1e-15);
}

TEST(CriticalForce, NoArrestedRampMeansNoFc) {
  synth::CosineRun flowing = synth::ramp_run(1, 0.4, 0.1, 3000, 0.3);
  flowing.arrested = false;
  synth::CosineRun fixed;
  auto c = wa::critical_force(digests_of({flowing, fixed}));
  EXPECT_FALSE(c.has_F_c());
  EXPECT_TRUE(std::isnan(c.nu_cosine));
  EXPECT_TRUE(has_warning(c, "no ramp run arrested after flowing")) << all_warnings(c);
  EXPECT_EQ(*wa::missing_F_c_reason(c),
            "no run held after a flowing start and no ramp run arrested after flowing: F_c is not determined");
  EXPECT_EQ(c.reading, wa::Reading::None);
  c = wa::critical_force(digests_of({fixed}));
  EXPECT_TRUE(has_warning(c, "no decreasing-ramp runs")) << all_warnings(c);
}

TEST(CriticalForce, AForceHeldAfterARampIsAFixedForceRunFromAFlowingStart) {
  synth::CosineRun held = synth::ramp_run(2, 0.4, 0.25, 100, 0.25);
  held.time = 1000;  // ramped down to 0.25 within 100 tau, then held
  held.arrest_time = 600;
  synth::CosineRun rest;  // the same force from rest
  rest.force_amplitude = 0.25;
  rest.arrested = true;
  rest.arrest_time = 10;
  rest.arrest_force = 0.25;
  const auto c = wa::critical_force(digests_of({synth::ramp_run(1, 0.4, 0.1, 3000, 0.2), held, rest}));
  EXPECT_EQ(c.runs.ramp, 1);
  EXPECT_EQ(c.runs.fixed_force, 2);
  EXPECT_NEAR(c.F_c_ramp, 0.2, 1e-15);  // the held run is no ramp measurement
  ASSERT_EQ(c.fixed_force.size(), 2u);
  EXPECT_EQ(c.fixed_force[0].start, "rest");
  EXPECT_EQ(c.fixed_force[1].start, "ramp");
  EXPECT_DOUBLE_EQ(c.fixed_force[1].force, 0.25);
  EXPECT_EQ(wa::critical_force_from_json(wa::to_json(c)).fixed_force[1].start, "ramp");
}

namespace {
// A run ramped from 0.4 to `force` within 100 tau, then held to t = 2000; arrested at t = 900 when `arrests`.
synth::CosineRun held_at(double force, std::uint64_t seed, bool arrests) {
  synth::CosineRun r = synth::ramp_run(seed, 0.4, force, 100, force);
  r.time = 2000;
  r.arrested = arrests;
  r.arrest_time = arrests ? 900 : 0;
  r.arrest_force = arrests ? force : 0;
  return r;
}
}  // namespace

TEST(CriticalForce, HeldRunsBracketTheSustainingForce) {
  synth::CosineRun rest;  // from rest, flows: not a held run, no part of the bracket
  rest.force_amplitude = 0.27;
  // At 0.25 two of three trajectories arrest (arrested); at 0.30 one of three arrests early (flowing: a single
  // stochastic arrest among flowing seeds does not move the bracket).
  const auto c = wa::critical_force(digests_of({synth::ramp_run(1, 0.4, 0.1, 3000, 0.2), held_at(0.22, 1, true),
                                                held_at(0.25, 1, true), held_at(0.25, 2, true), held_at(0.25, 3, false),
                                                held_at(0.30, 1, false), held_at(0.30, 2, true), held_at(0.30, 3, false),
                                                held_at(0.35, 1, false), rest}));
  EXPECT_EQ(c.reading, wa::Reading::Sustained);
  EXPECT_NEAR(c.F_c, 0.275, 1e-15);  // the bracket's midpoint, not the ramp's 0.2
  EXPECT_NEAR(c.F_c_ramp, 0.2, 1e-15);
  EXPECT_DOUBLE_EQ(c.sustained.F_low, 0.25);   // the highest arrested force below F_high
  EXPECT_DOUBLE_EQ(c.sustained.F_high, 0.30);  // the lowest flowing force
  EXPECT_DOUBLE_EQ(c.sustained.hold, 1900);    // time 2000 less the ramp's 100 tau
  EXPECT_DOUBLE_EQ(c.sustained.nu_low, 0.25 * 18 / (8 * 0.05));
  EXPECT_DOUBLE_EQ(c.sustained.nu_high, 0.30 * 18 / (8 * 0.05));
  EXPECT_TRUE(has_warning(c, "F_c_ramp = 0.2 of the slowest ramp lies below sustained.F_low = 0.25")) << all_warnings(c);
  const auto back = wa::critical_force_from_json(wa::to_json(c));
  EXPECT_DOUBLE_EQ(back.sustained.F_low, 0.25);
  EXPECT_DOUBLE_EQ(back.sustained.F_high, 0.30);
  EXPECT_DOUBLE_EQ(back.sustained.nu_high, c.sustained.nu_high);

  // A flow that survives a smaller force than one that arrested: the lowest flowing force is the upper end,
  // and no arrest lies below it, so the bracket is open.
  const auto d = wa::critical_force(digests_of({synth::ramp_run(1, 0.4, 0.1, 3000, 0.26), held_at(0.22, 1, false),
                                                held_at(0.25, 1, true)}));
  EXPECT_DOUBLE_EQ(d.sustained.F_high, 0.22);
  EXPECT_TRUE(std::isnan(d.sustained.F_low));
  EXPECT_EQ(d.reading, wa::Reading::Ramp);
  EXPECT_TRUE(wa::to_json(d)["sustained"]["F_low"].is_null());
  // No held runs: no bracket.
  const auto e = wa::critical_force(digests_of({synth::ramp_run(1, 0.4, 0.1, 3000, 0.2), rest}));
  EXPECT_TRUE(std::isnan(e.sustained.F_low) && std::isnan(e.sustained.F_high));
}

// The Student-t quantiles at 68.27 % coverage in closed form: dof 1 (Cauchy) tan(pi a / 2), dof 2
// sqrt(2 a^2 / (1 - a^2)), a the coverage.
constexpr double kCoverage = 0.682689492137;
double t_dof1() { return std::tan(M_PI * kCoverage / 2); }
double t_dof2() { return std::sqrt(2 * kCoverage * kCoverage / (1 - kCoverage * kCoverage)); }

TEST(CriticalForce, StudentTFactorsOfFewSeeds) {
  EXPECT_NEAR(wa::student_t_factor(2), t_dof1(), 1e-9);
  EXPECT_NEAR(wa::student_t_factor(3), t_dof2(), 1e-9);
  EXPECT_GT(wa::student_t_factor(30), 1.0);
  EXPECT_LT(wa::student_t_factor(30), 1.02);
  EXPECT_TRUE(std::isnan(wa::student_t_factor(1)));
  const double x[] = {0.30, 0.34};
  const auto e = wa::mean_with_t_stderr(x);
  EXPECT_NEAR(e.err, 0.02 * t_dof1(), 1e-12);
}

TEST(CriticalForce, SustainedErrorCombinesTheSeedsScatterAndTheBracketWidth) {
  // Seed 1 arrests at 0.20 and flows at 0.22 (midpoint 0.21, half-width 0.01); seed 2 arrests at 0.22 and
  // flows at 0.24 (0.23, 0.01); seed 3 arrests at 0.22 and flows at 0.26 (0.24, 0.02). Together: the largest
  // arrest 0.22, the smallest force above it with no arrest 0.24.
  const auto c = wa::critical_force(digests_of({held_at(0.20, 1, true), held_at(0.22, 1, false), held_at(0.22, 2, true),
                                                held_at(0.24, 2, false), held_at(0.22, 3, true), held_at(0.26, 3, false),
                                                synth::ramp_run(1, 0.4, 0.0, 3000, 0.12)}));
  EXPECT_EQ(c.reading, wa::Reading::Sustained);
  EXPECT_NEAR(c.F_c, 0.23, 1e-15);
  EXPECT_NEAR(c.sustained.half_width, 0.01, 1e-15);
  EXPECT_EQ(c.sustained.seeds, 3);
  const double mean = (0.21 + 0.23 + 0.24) / 3;
  const double sd = std::sqrt((std::pow(0.21 - mean, 2) + std::pow(0.23 - mean, 2) + std::pow(0.24 - mean, 2)) / 2);
  const double seed_err = t_dof2() * sd / std::sqrt(3.0);
  EXPECT_NEAR(c.sustained.seed_err, seed_err, 1e-12);
  EXPECT_NEAR(c.F_c_err, std::hypot(seed_err, 0.01), 1e-12);
  EXPECT_NEAR(c.nu_cosine, 0.23 * 18 / (8 * 0.05), 1e-12);
  EXPECT_NEAR(c.nu_cosine_err, c.F_c_err * 18 / (8 * 0.05), 1e-12);
  EXPECT_EQ(c.runs_used, 6);
  EXPECT_EQ(c.run_ids.size(), 6u);
  EXPECT_NEAR(c.F_c_ramp, 0.12, 1e-15);  // the ramp stays as the quick estimate
  EXPECT_FALSE(has_warning(c, "F_c is the ramp reading")) << all_warnings(c);
  // The same bracket from the sustained reading alone.
  const auto runs = digests_of({held_at(0.20, 1, true), held_at(0.22, 1, false), held_at(0.22, 2, true),
                                held_at(0.24, 2, false), held_at(0.22, 3, true), held_at(0.26, 3, false)});
  const wa::SustainedForce s = wa::sustained_force(runs);
  EXPECT_NEAR(s.F_c, 0.23, 1e-15);
  EXPECT_NEAR(s.F_c_err, c.F_c_err, 1e-15);
  const auto back = wa::critical_force_from_json(wa::to_json(c));
  EXPECT_EQ(back.reading, wa::Reading::Sustained);
  EXPECT_DOUBLE_EQ(back.sustained.seed_err, c.sustained.seed_err);
  EXPECT_EQ(back.sustained.seeds, 3);
}

TEST(CriticalForce, AgreeingSeedsStillCarryTheBracketWidth) {
  // Two seeds with the same bracket [0.22, 0.24]: no scatter, but the error is the half-width, never 0.
  const auto two = wa::critical_force(digests_of({held_at(0.22, 1, true), held_at(0.24, 1, false),
                                                  held_at(0.22, 2, true), held_at(0.24, 2, false)}));
  EXPECT_NEAR(two.F_c, 0.23, 1e-15);
  EXPECT_NEAR(two.sustained.seed_err, 0, 1e-15);
  EXPECT_NEAR(two.F_c_err, 0.01, 1e-15);
  // One seed: its half-width, with a warning that the scatter is not measured.
  const auto one = wa::critical_force(digests_of({held_at(0.22, 1, true), held_at(0.26, 1, false)}));
  EXPECT_NEAR(one.F_c, 0.24, 1e-15);
  EXPECT_NEAR(one.F_c_err, 0.02, 1e-15);
  EXPECT_TRUE(has_warning(one, "fewer than 2 seeds")) << all_warnings(one);
  // Held runs that do not bracket (all flow): no sustained reading; the ramp reading, labelled, takes over.
  const auto open = wa::critical_force(digests_of({held_at(0.22, 1, false), synth::ramp_run(1, 0.4, 0.0, 3000, 0.15)}));
  EXPECT_EQ(open.reading, wa::Reading::Ramp);
  EXPECT_NEAR(open.F_c, 0.15, 1e-15);
  EXPECT_TRUE(std::isnan(open.sustained.F_c));
}

TEST(CriticalForce, ARampFollowedByAHoldAtItsFinalForceIsStillARamp) {
  // From 0.1 to 0 over 2000 tau, the run lasts 2100 tau: arrested at t = 1500 tau, F = 0.025.
  synth::CosineRun r = synth::ramp_run(1, 0.1, 0.0, 2000, 0.025);
  r.time = 2100;
  ASSERT_NEAR(r.arrest_time, 1500, 1e-9);
  synth::CosineRun in_hold = synth::ramp_run(2, 0.1, 0.0, 2000, 0.0);
  in_hold.time = 2100;
  in_hold.arrest_time = 2050;  // arrested in the hold, at F = 0: no reading of the ramp
  const auto c = wa::critical_force(digests_of({r, in_hold}));
  EXPECT_EQ(c.runs.ramp, 2);
  EXPECT_EQ(c.runs.fixed_force, 0);
  ASSERT_EQ(c.ramps.size(), 1u);
  EXPECT_EQ(c.ramps[0].arrested, 1);
  EXPECT_EQ(c.ramps[0].arrested_in_hold, 1);
  EXPECT_EQ(c.reading, wa::Reading::Ramp);
  EXPECT_NEAR(c.F_c, 0.025, 1e-15);
  EXPECT_NEAR(c.F_c_ramp_rate, 0.1 / 2000, 1e-18);
  EXPECT_FALSE(has_warning(c, "no decreasing-ramp runs")) << all_warnings(c);
  EXPECT_TRUE(has_warning(c, "1 run arrested after the ramp, in the hold")) << all_warnings(c);
}

TEST(CriticalForce, RefusesRunsOfSeveralPointsAndGroupsByPoint) {
  synth::CosineRun a = synth::ramp_run(1, 0.4, 0.1, 3000, 0.3), b = a;
  b.phi = 0.8;
  const auto runs = digests_of({b, a, a});
  EXPECT_THROW(wa::critical_force(runs), std::invalid_argument);
  EXPECT_THROW(wa::critical_force(std::vector<wa::CosineDigest>{}), std::invalid_argument);
  const auto groups = wa::group_by_point(runs);
  ASSERT_EQ(groups.size(), 2u);
  EXPECT_DOUBLE_EQ(groups[0].key.phi, 0.78);
  EXPECT_EQ(groups[0].runs.size(), 2u);
  EXPECT_DOUBLE_EQ(groups[1].key.phi, 0.8);
}

TEST(CriticalForce, ShearNuIsTheFitsExtrapolatedNu) {
  wa::Fit fit;
  fit.theory.nu_measured = 1.7;
  fit.theory.nu_measured_err = 0.05;
  const auto nu = wa::shear_nu(fit);
  ASSERT_TRUE(nu);
  EXPECT_DOUBLE_EQ(nu->value, 1.7);
  EXPECT_DOUBLE_EQ(nu->err, 0.05);
  fit.theory.nu_measured = std::nan("");
  EXPECT_FALSE(wa::shear_nu(fit));
}

TEST(CriticalForce, JsonRoundTripIsExactAndErrorsNameThePath) {
  synth::CosineRun never = synth::ramp_run(3, 0.4, 0.1, 3000, 0.4);
  synth::CosineRun fixed;
  const auto runs = digests_of({synth::ramp_run(1, 0.4, 0.1, 3000, 0.30), synth::ramp_run(2, 0.4, 0.1, 3000, 0.34),
                                synth::ramp_run(1, 0.4, 0.1, 300, 1.0 / 3.0), never, fixed});
  for (const auto& c : {wa::critical_force(runs, wa::ShearNu{1.6, 0.08}), wa::critical_force(runs)}) {
    const json once = wa::to_json(c);
    const json twice = wa::to_json(wa::critical_force_from_json(once));
    EXPECT_EQ(once.dump(), twice.dump());
  }
  json bad = wa::to_json(wa::critical_force(runs));
  bad["ramps"][1]["F_c_err"] = "small";
  EXPECT_EQ(field_of_error([&] { wa::critical_force_from_json(bad); }), "ramps[1].F_c_err");
  bad = wa::to_json(wa::critical_force(runs));
  bad.erase("nu_cosine");
  EXPECT_EQ(field_of_error([&] { wa::critical_force_from_json(bad); }), "nu_cosine");
}
