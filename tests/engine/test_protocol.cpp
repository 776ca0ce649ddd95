// Whole runs through the public entry point: energy balance, conservation, packing limits, stability
// guards, determinism.
#include <gtest/gtest.h>

#include <cmath>

#include <nlohmann/json.hpp>

#include "engine/packing.h"
#include "wetgran/engine.h"

using namespace wetgran;

namespace {

RunSpec small_run(double phi, double eps, double shear_rate, double L, double strain) {
  RunSpec s;
  s.phi = phi;
  s.eps = eps;
  s.shear_rate = shear_rate;
  s.L = L;
  s.strain = strain;
  s.strain_skip = strain / 3;
  s.snapshots = 30;
  s.frame = false;
  return s;
}

nlohmann::json protocol_without_timings(const RunResult& r) {
  nlohmann::json j = to_json(r);
  j.erase("cpu_seconds");
  j.erase("wall_seconds");
  return j;
}

}  // namespace

TEST(Protocol, SteadyShearInjectedPowerBalancesRuptureDissipation) {
  // sigma_xy shear_rate L^2, averaged over the measured window, equals eps x rupture rate.
  RunSpec s = small_run(0.78, 0.05, 0.05, 14.0, 4.0);
  const RunResult r = run_simulation(s);
  ASSERT_EQ(r.status, wetgran::RunStatus::Ok) << r.error;
  // The windows tile the measured interval (strain_skip, strain], as the ruptures counted in the summary.
  const double mean_xy = r.summary.window_stress_mean.xy;
  const double t_measured = (s.strain - s.strain_skip) / s.shear_rate;
  const double injected = mean_xy * s.shear_rate * s.L * s.L * t_measured;
  const double dissipated = s.eps * r.summary.ruptures;
  EXPECT_GT(mean_xy, 0.0) << "sigma_xy > 0 in steady shear";
  EXPECT_NEAR(injected / dissipated, 1.0, 0.05);
  ASSERT_TRUE(r.summary.energy_balance_residual.has_value());
  EXPECT_LT(std::abs(*r.summary.energy_balance_residual), 0.02);
  EXPECT_GT(r.summary.nu_measured, 0.5);
}

TEST(Protocol, LargeBoxCountsEveryStepAndIsReproducible) {
  // At L = 70 (N ~ 4,900: 19 list blocks, pairs across blocks and across the Lees-Edwards boundary)
  // each step must enter the ledger and the window averages, and the run must stay reproducible.
  RunSpec s = small_run(0.8, 0.05, 0.1, 70.0, 0.3);
  s.snapshots = 4;
  const RunResult r = run_simulation(s);
  ASSERT_EQ(r.status, wetgran::RunStatus::Ok) << r.error;
  ASSERT_EQ(r.snapshots.size(), 4u);
  for (std::size_t k = 1; k < r.snapshots.size(); ++k) {
    const auto steps = std::llround((r.snapshots[k].time - r.snapshots[k - 1].time) / r.dt);
    EXPECT_EQ(r.snapshots[k].window_steps, steps) << "snapshot " << k;
  }
  ASSERT_TRUE(r.summary.energy_balance_residual.has_value());
  EXPECT_LT(std::abs(*r.summary.energy_balance_residual), 1e-3);
  EXPECT_GT(r.summary.ruptures, 0);
  EXPECT_EQ(protocol_without_timings(r).dump(), protocol_without_timings(run_simulation(s)).dump());
}

TEST(Protocol, UnshearedBoxConservesEnergyPlusRuptureLosses) {
  RunSpec s = small_run(0.7, 0.05, 0.0, 12.0, 30.0);  // unsheared: strain is time
  s.velocity_noise = 0.4;                              // enough kinetic energy to break bridges
  const RunResult r = run_simulation(s);
  ASSERT_EQ(r.status, wetgran::RunStatus::Ok) << r.error;
  EXPECT_GT(r.snapshots.back().ruptures, 20) << "bridges ruptured";
  EXPECT_LT(r.summary.energy_error_max, 2e-3);
  for (const auto& snap : r.snapshots) {
    EXPECT_EQ(snap.energy.work, 0.0);
    EXPECT_NEAR(snap.energy.total + snap.energy.dissipated, r.snapshots.front().energy.total +
                                                                r.snapshots.front().energy.dissipated,
                2e-3 * r.N * 0.01 + 1e-3 * std::abs(snap.energy.dissipated));
  }
}

TEST(Protocol, PackingAtPhi086Succeeds) {
  engine::Particles p;
  engine::Random rng(11);
  const auto rep = engine::pack_disks(p, 16.0, 0.86, rng);
  EXPECT_NEAR(rep.phi_actual, 0.86, 0.01);
  EXPECT_LT(rep.max_overlap, 0.05 * units::kRadiusSmall);
  RunSpec s = small_run(0.86, 0.05, 0.05, 10.0, 0.5);
  const RunResult r = run_simulation(s);
  EXPECT_EQ(r.status, wetgran::RunStatus::Ok) << r.error;
}

TEST(Protocol, TooLargeTimeStepFailsWithReasonNotNaN) {
  RunSpec s = small_run(0.8, 0.05, 0.05, 10.0, 1.0);
  s.dt = 0.08;
  const RunResult r = run_simulation(s);
  EXPECT_EQ(r.status, wetgran::RunStatus::Failed);
  EXPECT_NE(r.error.find("step "), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("t = "), std::string::npos) << r.error;
  const bool names_quantity = r.error.find("overlap") != std::string::npos ||
                              r.error.find("energy") != std::string::npos ||
                              r.error.find("non-finite") != std::string::npos ||
                              r.error.find("displacement") != std::string::npos;
  EXPECT_TRUE(names_quantity) << r.error;
  const std::string text = to_json(r).dump();
  EXPECT_EQ(text.find("nan"), std::string::npos);
  for (const auto& snap : r.snapshots) EXPECT_TRUE(std::isfinite(snap.stress.xy));
}

TEST(Protocol, SameSeedIsBitIdenticalOtherSeedDiffers) {
  RunSpec s = small_run(0.78, 0.05, 0.1, 10.0, 1.0);
  const auto a = protocol_without_timings(run_simulation(s));
  const auto b = protocol_without_timings(run_simulation(s));
  EXPECT_EQ(a.dump(), b.dump());
  s.seed = 2;
  const auto c = protocol_without_timings(run_simulation(s));
  EXPECT_NE(a["snapshots"].dump(), c["snapshots"].dump());
}

TEST(Protocol, DryRunHasNoBridgesAndVerletRuns) {
  RunSpec s = small_run(0.8, 0.0, 0.1, 10.0, 1.0);
  s.integrator = Integrator::Verlet;
  const RunResult r = run_simulation(s);
  ASSERT_EQ(r.status, wetgran::RunStatus::Ok) << r.error;
  for (const auto& snap : r.snapshots) EXPECT_EQ(snap.bridges, 0);
  EXPECT_EQ(r.summary.ruptures, 0);
}

TEST(Protocol, StopFlagCancels) {
  RunSpec s = small_run(0.78, 0.05, 0.05, 10.0, 10.0);
  std::atomic<bool> stop{false};
  double last = 0;
  RunControl c;
  c.stop = &stop;
  c.on_progress = [&](const Progress& p) {
    last = p.fraction;
    if (p.fraction > 0.1) stop = true;
  };
  const RunResult r = run_simulation(s, c);
  EXPECT_EQ(r.status, wetgran::RunStatus::Cancelled);
  EXPECT_GT(last, 0.1);
  EXPECT_LT(last, 0.2);
}

TEST(Protocol, ProfilesAndWindowCanBeSwitchedOff) {
  RunSpec s = small_run(0.78, 0.05, 0.1, 10.0, 1.0);
  s.profiles = false;
  s.window = false;
  const auto j = to_json(run_simulation(s));
  ASSERT_EQ(j["status"], "ok");
  EXPECT_FALSE(j["snapshots"][0].contains("stripes"));
  EXPECT_FALSE(j["snapshots"][0].contains("window"));
  s.profiles = s.window = true;
  const auto k = to_json(run_simulation(s));
  EXPECT_EQ(k["snapshots"][0]["stripes"]["v_y"].size(), 10u);
  EXPECT_EQ(k["snapshots"][1]["window"]["v_y"].size(), 10u);  // the first snapshot has no window
  // The instantaneous observables do not depend on whether the window ones are computed.
  EXPECT_EQ(j["snapshots"][5]["stress"].dump(), k["snapshots"][5]["stress"].dump());
}

TEST(Protocol, StopFlagIsHonouredDuringThePacking) {
  // Set before the run: it must end in the packing, before any step (not at the first check of the loop).
  RunSpec s = small_run(0.84, 0.05, 0.05, 60.0, 10.0);  // near jamming: a long FIRE relaxation
  std::atomic<bool> stop{true};
  RunControl c;
  c.stop = &stop;
  const RunResult r = run_simulation(s, c);
  EXPECT_EQ(r.status, wetgran::RunStatus::Cancelled);
  EXPECT_EQ(r.steps, 0);
  EXPECT_EQ(r.error, "cancelled during the initial packing");
  EXPECT_TRUE(r.snapshots.empty());
}
