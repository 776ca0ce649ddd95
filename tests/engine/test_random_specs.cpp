// Randomized specs over the whole allowed parameter box: every spec is either refused with a
// ValidationError, or runs to "ok" with finite numbers everywhere in its result, or to "failed" with a
// reason -- never a crash, undefined behaviour or another exception. Fixed seed: the same draws every run.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <random>
#include <map>
#include <string>

#include <nlohmann/json.hpp>

#include "wetgran/engine.h"
#include "wetgran/run/run_cost.h"
#include "wetgran/parameters/run_parameters.h"
#include "wetgran/run/run_spec.h"

using namespace wetgran;

namespace {

constexpr int kDraws = 1500;  // about a fifth of them run (the rest are refused, which is cheap)
// The step budget of one drawn run (see clamp_to_budget).
constexpr double kMaxSteps = 2000, kMaxL = 12;
constexpr int kMaxSnapshots = 200;

class Draw {
 public:
  explicit Draw(std::uint64_t seed) : rng_(seed) {}
  double u() { return std::uniform_real_distribution<double>(0.0, 1.0)(rng_); }
  bool chance(double p) { return u() < p; }
  double log_uniform(double lo, double hi) { return lo * std::pow(hi / lo, u()); }

  // A value in r: an edge now and then (lo, hi, -0 for a zero, the smallest positive double for an open
  // zero), now and then just outside the range; else uniform, or, for a range spanning decades,
  // log-uniform: mostly over the decades runs use (typical), sometimes over the whole range (down to
  // 1e-300 when it starts at 0).
  double in(const FieldRange& r, double typical_lo = 0, double typical_hi = 0) {
    const double p = u();
    if (p < 0.04) return r.lo_open ? (r.lo == 0 ? 5e-324 : std::nextafter(r.lo, r.hi)) : (r.lo == 0 ? -0.0 : r.lo);
    if (p < 0.08) return r.hi_open ? std::nextafter(r.hi, r.lo) : r.hi;
    if (p < 0.10) return chance(0.5) ? r.lo - 0.01 * (r.hi - r.lo) : r.hi * 1.01 + 1e-3;  // refused
    if (typical_hi == 0) return r.lo + u() * (r.hi - r.lo);
    if (p < 0.25) return log_uniform(std::max(r.lo, 1e-300), r.hi);
    return log_uniform(typical_lo, typical_hi);
  }

 private:
  std::mt19937_64 rng_;
};

nlohmann::json draw_spec(Draw& d) {
  const auto R = [](const char* name) { return run_parameter(name).range; };
  nlohmann::json j;
  j["phi"] = d.in(R("phi"));
  j["eps"] = d.in(R("eps"), 1e-3, 1);
  j["shear_rate"] = d.in(R("shear_rate"), 1e-3, 10);
  j["L"] = d.in(R("L"), 5, 2000);
  j["seed"] = d.chance(0.1) ? (std::uint64_t{1} << 53) : static_cast<std::uint64_t>(d.u() * 1e15);
  j["strain"] = d.in(R("strain"), 1e-3, 1e6);
  const double strain = j["strain"].get<double>();
  j["strain_skip"] = d.chance(0.1) ? 0.0 : d.u() * (strain > 0 ? strain : 1.0);
  j["snapshots"] = static_cast<std::int64_t>(std::llround(d.log_uniform(1, R("snapshots").hi)));
  j["C"] = d.in(R("C"), 10, 1e8);
  j["alpha"] = d.chance(0.2) ? 1.5 : d.chance(0.1) ? 1.0 : d.in(R("alpha"));
  if (d.chance(0.5)) {
    j["dt"] = "auto";
  } else {
    j["dt"] = d.in(R("dt"), 1e-5, 0.1);
  }
  j["dt_factor"] = d.in(R("dt_factor"), 0.1, 100);
  j["integrator"] = d.chance(0.5) ? "gear5" : "verlet";
  j["skin"] = d.in(R("skin"), 0.01, 2);
  j["velocity_noise"] = d.in(R("velocity_noise"), 1e-4, 10);
  j["max_overlap"] = d.in(R("max_overlap"), 0.01, 1);
  j["energy_tol"] = d.in(R("energy_tol"), 1e-4, 1e6);
  j["profiles"] = d.chance(0.5);
  j["window"] = d.chance(0.5);
  j["frame"] = d.chance(0.5);
  return j;
}

// Keeps each run small: L down to kMaxL (the physics is local; only N changes), strain (and strain_skip
// with it, the same fraction of the run) scaled down until the run takes at most kMaxSteps steps, and
// snapshots down to kMaxSnapshots (the result's size). Nothing else changes.
RunSpec clamp_to_budget(RunSpec s) {
  s.L = std::min(s.L, kMaxL);
  s.snapshots = std::min(s.snapshots, kMaxSnapshots);
  for (int k = 0; k < 60 && estimate_cost(s).steps > kMaxSteps; ++k) {
    const double f = 0.98 * kMaxSteps / estimate_cost(s).steps;
    s.strain *= f;
    s.strain_skip *= f;
  }
  return s;
}

// Every number in the result is finite; the only null allowed is energy_balance_residual (no work done).
void expect_finite(const nlohmann::json& j, const std::string& path, const std::string& spec) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) expect_finite(v, path + "." + k, spec);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) expect_finite(j[i], path + "[" + std::to_string(i) + "]", spec);
  } else if (j.is_number_float()) {
    EXPECT_TRUE(std::isfinite(j.get<double>())) << path << " in " << spec;
  } else if (j.is_null()) {
    EXPECT_EQ(path, ".summary.energy_balance_residual") << spec;
  }
}

}  // namespace

TEST(RandomSpecs, RefusedOrOkWithFiniteNumbersOrFailedWithReason) {
  Draw d(20240611);
  int refused = 0, ok = 0, failed = 0;
  std::map<std::string, int> refused_fields;
  for (int k = 0; k < kDraws; ++k) {
    const nlohmann::json j = draw_spec(d);
    const std::string text = j.dump();
    RunSpec s;
    try {
      s = run_spec_from_json(j);
    } catch (const ValidationError& e) {
      ++refused;
      ++refused_fields[e.field()];
      EXPECT_TRUE(j.contains(e.field())) << e.what() << " for " << text;
      EXPECT_FALSE(e.allowed().empty()) << e.what();
      continue;
    }
    const RunSpec run = clamp_to_budget(s);
    ASSERT_NO_THROW(run.validate()) << "the clamped spec must stay valid: " << to_json(run).dump();
    RunResult res;
    ASSERT_NO_THROW(res = run_simulation(run)) << text;
    EXPECT_LE(res.steps, static_cast<std::int64_t>(kMaxSteps)) << text;
    const nlohmann::json out = to_json(res);
    if (res.status == wetgran::RunStatus::Ok) {
      ++ok;
      expect_finite(out, "", to_json(run).dump());
      EXPECT_EQ(res.steps, static_cast<std::int64_t>(estimate_cost(run).steps)) << text;
    } else {
      ++failed;
      EXPECT_EQ(res.status, wetgran::RunStatus::Failed) << text;
      EXPECT_FALSE(res.error.empty()) << text;
    }
  }
  std::printf("%d specs: %d refused (fields:", kDraws, refused);
  for (const auto& [f, count] : refused_fields) std::printf(" %s %d", f.c_str(), count);
  std::printf("), %d ok, %d failed\n", ok, failed);
  // The draws must exercise all three outcomes, else the test says little.
  EXPECT_GT(ok, kDraws / 20);
  EXPECT_GT(failed, kDraws / 30);
  EXPECT_GT(refused, kDraws / 10);
}
