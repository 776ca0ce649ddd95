// The stress protocol (docs/engine.md, Protocols; engine/stress_control.h): the feedback law in closed form
// where sigma_xy is known, the energy ledger, flow above and arrest below the flow stress, the arrest of a
// decreasing ramp, and the same bits on a rerun.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "wetgran/engine.h"
#include "result_physics.h"

using namespace wetgran;
using nlohmann::json;

namespace {

RunSpec stress_run(json extra) {
  json j = {{"protocol", "stress"}, {"phi", 0.78}, {"eps", 0.05}, {"L", 12.0}, {"seed", 1}, {"frame", false}};
  j.update(extra);
  return run_spec_from_json(j);
}

}  // namespace

// Two disks far apart, no noise: nothing touches, every disk moves with the affine profile, so sigma_xy = 0
// and the error is the imposed stress s: rate(t_n) = s t_n / m + s / eta and strain(t_n) = dt sum_k rate(t_k),
// the law's discrete solution. The rate is s/eta at once and grows at s/m: both constants of the law.
TEST(StressRun, FeedbackLawFollowsItsClosedFormWithoutContacts) {
  const double s = 0.02, m = 4.0, eta = 8.0;
  const RunSpec spec = run_spec_from_json({{"protocol", "stress"}, {"phi", 0.05}, {"eps", 0.0}, {"L", 5.0},
                                           {"seed", 1}, {"velocity_noise", 0.0}, {"stress", s},
                                           {"stress_inertia", m}, {"stress_damping", eta}, {"time", 4.0},
                                           {"time_skip", 0.0}, {"snapshots", 9}});
  const RunResult r = run_simulation(spec);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.error;
  ASSERT_EQ(r.N, 2);
  for (const Snapshot& snap : r.snapshots) {
    SCOPED_TRACE("t = " + std::to_string(snap.time));
    ASSERT_EQ(snap.contact.xy, 0.0) << "the disks must not touch";
    EXPECT_NEAR(snap.stress.xy, 0.0, 1e-15);
    const double n = std::round(snap.time / r.dt);
    EXPECT_NEAR(snap.shear_rate, s * snap.time / m + s / eta, 1e-12);
    const double strain = r.dt * (r.dt * s / m * n * (n + 1) / 2 + n * s / eta);
    EXPECT_NEAR(snap.strain, strain, 1e-12 + 1e-9 * strain);
    EXPECT_DOUBLE_EQ(snap.stress_target, s);
  }
  EXPECT_GT(r.snapshots.back().strain, 0.03) << "the box was sheared";
}

// A ramp of the imposed stress with no contacts: I(t) = (s0 t + (s1 - s0) t^2 / (2T)) / m.
TEST(StressRun, FeedbackLawIntegratesARampedStress) {
  const double s0 = 0.04, s1 = 0.0, T = 2.0, m = 2.0, eta = 1e9;
  const RunSpec spec = run_spec_from_json({{"protocol", "stress"}, {"phi", 0.05}, {"eps", 0.0}, {"L", 5.0},
                                           {"seed", 1}, {"velocity_noise", 0.0}, {"stress", s1},
                                           {"stress_start", s0}, {"ramp_time", T}, {"stress_inertia", m},
                                           {"stress_damping", eta}, {"time", 3.0}, {"time_skip", 0.0},
                                           {"snapshots", 7}});
  const RunResult r = run_simulation(spec);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.error;
  for (const Snapshot& snap : r.snapshots) {
    ASSERT_EQ(snap.contact.xy, 0.0);
    const double t = std::min(snap.time, T);
    const double rate = (s0 * t + (s1 - s0) * t * t / (2 * T)) / m;
    EXPECT_NEAR(snap.shear_rate, rate, 2 * r.dt * s0 / m) << "t = " << snap.time;  // Euler: one step's error
  }
}

// The boundary work sum of sigma_xy^ideal shear_rate L^2 dt balances the energy and the ruptures, also while
// the rate changes every step.
TEST(StressRun, EnergyLedgerCloses) {
  const RunResult r = run_simulation(stress_run({{"stress", 0.3}, {"time", 30.0}, {"time_skip", 5.0},
                                                 {"snapshots", 6}}));
  ASSERT_EQ(r.status, RunStatus::Ok) << r.error;
  EXPECT_GT(r.snapshots.back().energy.work, 10.0) << "the boundary did work";
  EXPECT_LT(r.summary.energy_error_max, 1e-3);
  ASSERT_TRUE(r.summary.energy_balance_residual);
  EXPECT_LT(std::abs(*r.summary.energy_balance_residual), 1e-2);
  for (const Snapshot& s : r.snapshots)
    EXPECT_LT(std::abs(s.energy.residual), 1e-3 * (s.energy.work + s.energy.dissipated)) << "t = " << s.time;
}

// Held well above the flow stress (sigma_a ~ 0.09 at phi 0.78, eps 0.05) the packing flows and the mean stress
// is the imposed one; held well below it, the packing at rest yields a little and arrests.
TEST(StressRun, FlowsAboveAndArrestsBelowTheFlowStress) {
  const RunResult above = run_simulation(stress_run({{"stress", 0.3}, {"time", 60.0}, {"time_skip", 20.0},
                                                     {"snapshots", 41}}));
  ASSERT_EQ(above.status, RunStatus::Ok) << above.error;
  EXPECT_TRUE(above.summary.startup.happened);
  EXPECT_FALSE(above.summary.stress_arrest.happened);
  EXPECT_GT(above.summary.shear_rate_mean, 0.05);
  EXPECT_NEAR(above.summary.window_stress_mean.xy, 0.3, 0.05) << "the controller holds the mean stress";

  const RunResult below = run_simulation(stress_run({{"stress", 0.02}, {"time", 60.0}, {"time_skip", 20.0},
                                                     {"snapshots", 11}}));
  ASSERT_EQ(below.status, RunStatus::Ok) << below.error;
  EXPECT_TRUE(below.summary.stress_arrest.happened);
  EXPECT_LT(std::abs(below.summary.shear_rate_mean), 2e-3);
  EXPECT_LT(below.summary.strain, 0.5);
}

// A decreasing ramp from a flowing state to zero: the flow starts, then arrests during the ramp, with its time
// and the imposed stress then.
TEST(StressRun, DecreasingRampArrestsAndReportsItsTime) {
  const RunResult r = run_simulation(stress_run({{"stress_start", 0.3}, {"stress", 0.0}, {"ramp_time", 60.0},
                                                 {"time", 90.0}, {"time_skip", 0.0}, {"snapshots", 31},
                                                 {"arrest_window", 10.0}}));
  ASSERT_EQ(r.status, RunStatus::Ok) << r.error;
  const auto& up = r.summary.startup;
  const auto& down = r.summary.stress_arrest;
  ASSERT_TRUE(up.happened);
  ASSERT_TRUE(down.happened);
  EXPECT_LT(*up.time, *down.time);
  EXPECT_GT(*down.time, 10.0);
  EXPECT_LT(*down.time, 80.0) << "at least one arrest_window before the end";
  EXPECT_NEAR(*down.stress, 0.3 * (1 - std::min(*down.time, 60.0) / 60.0), 1e-12) << "sigma_target at t_a";
  const json j = to_json(r)["summary"];
  EXPECT_EQ(j["arrest"]["arrested"], true);
  EXPECT_EQ(j["arrest"]["time"].get<double>(), *down.time);
  EXPECT_EQ(j["startup"]["started"], true);
  EXPECT_TRUE(j.contains("shear_rate_mean"));
  EXPECT_FALSE(j.contains("nu_measured"));
  const json snap = to_json(r)["snapshots"][3];
  EXPECT_TRUE(snap.contains("shear_rate") && snap.contains("stress_target") && snap.contains("strain"));
}

TEST(StressRun, SameSeedSameBits) {
  const RunSpec spec = stress_run({{"stress", 0.15}, {"time", 8.0}, {"time_skip", 2.0}, {"snapshots", 3}});
  EXPECT_EQ(test::physics(run_simulation(spec)), test::physics(run_simulation(spec)));
}
