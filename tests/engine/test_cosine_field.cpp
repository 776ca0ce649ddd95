// The cosine protocol (docs/engine.md, Protocols): the field on hand-made free disks, and whole runs through
// the public entry point: momentum, the energy ledger with the field's work, the flow amplitude V and the
// cosine profile, the arrest criterion, determinism, the result's fields.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "engine/arrest_watch.h"
#include "engine/cosine_field.h"
#include "engine/periodic_cosine.h"
#include "engine/simulation.h"
#include "engine/time_step.h"
#include "hand_made.h"
#include "wetgran/cosine_force.h"
#include "wetgran/engine.h"

using namespace wetgran;
using wetgran::testing::Disk;
using wetgran::testing::make_disks;

namespace {

constexpr double kTwoPi = 2.0 * units::kPi;

// A cosine run's spec as a request gives it (the parameter table's reader fills in the rest).
RunSpec cosine_spec(nlohmann::json extra) {
  nlohmann::json j = {{"protocol", "cosine"}, {"phi", 0.7}, {"eps", 0.05}, {"L", 10.0}, {"force_amplitude", 0.2},
                      {"time", 30.0},         {"time_skip", 10.0}, {"snapshots", 5}, {"frame", false}};
  j.update(extra);
  return run_spec_from_json(j);
}

nlohmann::json without_timings(const RunResult& r) {
  nlohmann::json j = to_json(r);
  j.erase("cpu_seconds");
  j.erase("wall_seconds");
  return j;
}

// Hand-made disks in a periodic box driven by the field alone (no protocol, no packing); the field's power
// is measured after each step as the protocol measures it, and integrated by the trapezoidal rule.
struct FieldWorld {
  RunSpec spec;
  engine::LeesEdwardsBox box;
  engine::NeighborList nl;
  engine::PairForces forces;
  engine::CosineField field;
  engine::Dynamics dyn;
  engine::Particles p;
  std::int64_t n = 0;
  double work = 0, power = 0;

  FieldWorld(engine::Particles particles, const RunSpec& s, double dt, const std::string& integrator)
      : spec(s),
        box(s.L, 0.0),
        nl(s.eps, 0.3, units::kRadiusLarge),
        forces(engine::HertzRepulsion(1e4, 1.5, units::kRadiusSmall, units::kRadiusLarge),
               engine::CapillaryBridge{1.0, s.eps}, s.eps > 0),
        field(s),
        dyn(box, nl, forces, engine::make_integrator(integrator), dt),
        p(std::move(particles)) {
    dyn.set_resort(false);  // the tests follow disks by index
    dyn.set_field(&field);
    dyn.start(p);
    field.measure(p, 0, p.size());
    power = field.power();
  }
  void run(std::int64_t steps) {
    const engine::Dynamics::BlockHook hook = [this](const engine::Particles& q, int b, int e) {
      field.measure(q, b, e);
    };
    for (std::int64_t k = 0; k < steps; ++k) {
      dyn.step(p, ++n, hook);
      work += 0.5 * dyn.dt() * (power + field.power());
      power = field.power();
    }
  }
  double kinetic() const {
    double e = 0;
    for (int i = 0; i < p.size(); ++i) e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
    return e;
  }
};

RunSpec free_disk_spec(double force) {
  RunSpec s;
  s.protocol = Protocol::Cosine;
  s.shear_rate = 0;
  s.L = 20.0;
  s.eps = 0.0;  // free disks: no bridges (the run's validation would refuse eps 0; the field does not care)
  s.force_amplitude = force;
  s.force_start = -1;
  s.ramp_time = 0;
  return s;
}

}  // namespace

TEST(PeriodicCosine, WithinItsStatedErrorOfTheExactCosineEverywhere) {
  // The exact value from long double cosl of 2 pi u in long double (64-bit mantissa: its own error is far
  // below the bound). Evenly spaced u, then every double within 64 ulps of the points where the range
  // reduction switches or the cosine is 0 or +-1.
  auto error = [](double u) {
    const long double exact = std::cos(2.0L * 3.14159265358979323846264338327950288L * static_cast<long double>(u));
    return static_cast<double>(std::fabs(static_cast<long double>(engine::periodic_cosine(u)) - exact));
  };
  double worst = 0, worst_u = 0;
  auto note = [&](double u) {
    const double e = error(u);
    if (e > worst) worst = e, worst_u = u;
  };
  constexpr int kSteps = 1 << 22;
  for (int k = 0; k <= kSteps; ++k) note(static_cast<double>(k) / kSteps);
  for (double c : {0.0, 0.25, 0.5, 0.75, 1.0}) {
    double up = c, down = c;
    for (int k = 0; k < 64; ++k) {
      if (up <= 1.0) note(up);
      if (down >= 0.0) note(down);
      up = std::nextafter(up, 2.0);
      down = std::nextafter(down, -1.0);
    }
  }
  EXPECT_LE(worst, engine::kPeriodicCosineMaxError) << "at u = " << worst_u;
  EXPECT_GT(worst, 0.0) << "an exact polynomial would mean the test compares the function with itself";
}

TEST(CosineField, EachFreeDiskFeelsTheCosineLessTheMean) {
  // Three disks far apart (no pair forces) at x with different cosines; the force on each is
  // F cos(2 pi x / L) minus the mean of the three, along y only, and the forces sum to zero.
  const RunSpec s = free_disk_spec(0.3);
  const double xs[] = {1.0, 2.0, 9.0};
  for (const std::string integ : {"gear5", "verlet"}) {
    FieldWorld w(make_disks({{xs[0], 3.0, 0, 0, false}, {xs[1], 10.0, 0, 0, true}, {xs[2], 16.0, 0, 0, false}}), s,
                 1e-3, integ);
    double mean = 0;
    for (double x : xs) mean += s.force_amplitude * std::cos(kTwoPi * x / s.L) / 3.0;
    ASSERT_GT(std::abs(mean), 0.05) << "a mean large enough to see";
    double total = 0;
    for (int i = 0; i < 3; ++i) {
      const double expected = s.force_amplitude * std::cos(kTwoPi * xs[i] / s.L) - mean;
      EXPECT_NEAR(w.p.fy[i], expected, 1e-15) << integ << " disk " << i;
      EXPECT_EQ(w.p.fx[i], 0.0) << integ;
      total += w.p.fy[i];
    }
    EXPECT_NEAR(total, 0.0, 1e-15) << integ;
    EXPECT_NEAR(w.field.mean_force(), mean, 1e-15) << integ;
  }
}

TEST(CosineField, FlowAmplitudeOfACosineProfileIsItsAmplitude) {
  // Four disks at x = 0, L/4, L/2, 3L/4 moving with v_y = V0 cos(2 pi x / L): V = (2/N) sum v_y cos = V0,
  // and the field's power is sum_i F_i' v_y,i.
  const RunSpec s = free_disk_spec(0.3);
  const double v0 = 0.7;
  std::vector<Disk> disks;
  for (int k = 0; k < 4; ++k) {
    const double x = k * s.L / 4;
    disks.push_back({x, 2.0 + 5.0 * k, 0.0, v0 * std::cos(kTwoPi * x / s.L), k % 2 == 1});
  }
  FieldWorld w(make_disks(disks), s, 1e-3, "gear5");
  EXPECT_NEAR(w.field.flow_amplitude(), v0, 1e-15);
  double power = 0;
  for (int i = 0; i < 4; ++i) power += w.field.disk_force(i) * w.p.vy[i];
  EXPECT_NEAR(w.field.power(), power, 1e-15);
  EXPECT_NEAR(w.field.power(), 2 * s.force_amplitude * v0, 1e-14) << "sum F cos^2 V0 over the four disks";
}

TEST(CosineField, FieldWorkOnFreeDisksEqualsTheKineticEnergyGained) {
  // Two free disks from rest: nothing but the field acts, so the trapezoidal work of the measured power
  // equals the kinetic energy gained, up to the integrator's error. The force follows a ramp: each step's
  // force is F(t) at that step's time.
  RunSpec s = free_disk_spec(0.1);
  s.force_start = 0.5;
  s.ramp_time = 2.0;
  for (const std::string integ : {"gear5", "verlet"}) {
    const double dt = engine::auto_time_step(1e4, 1.5, 0.0);
    FieldWorld w(make_disks({{3.0, 5.0, 0, 0, false}, {12.0, 15.0, 0, 0, true}}), s, dt, integ);
    w.run(static_cast<std::int64_t>(1.0 / dt));
    EXPECT_DOUBLE_EQ(w.field.force(), field_force_at(s, w.n * dt)) << integ << ": F at the step's time, on the ramp";
    w.run(static_cast<std::int64_t>(2.0 / dt));
    const double gained = w.kinetic();
    ASSERT_GT(gained, 1e-2) << integ << ": the field moved the disks";
    EXPECT_NEAR(w.work, gained, 1e-6 * gained) << integ;
    // The field acts along y only; the mean removal keeps the total momentum zero.
    EXPECT_EQ(w.p.vx[0], 0.0) << integ;
    EXPECT_NEAR(w.p.mass[0] * w.p.vy[0] + w.p.mass[1] * w.p.vy[1], 0.0, 1e-12) << integ;
  }
}

TEST(CosineRun, TotalMomentumStaysZero) {
  // A wet packing driven hard: pair forces and the field together keep sum m v at its initial zero.
  for (const char* integ : {"gear5", "verlet"}) {
    const RunSpec s = cosine_spec({{"force_amplitude", 0.5}, {"time", 1.0}, {"time_skip", 0.0}, {"integrator", integ}});
    engine::Simulation sim(s, {});
    RunResult res;
    sim.setup(res);
    const auto& p = sim.particles();
    double vmax = 0;
    for (std::int64_t n = 1; n <= 400; ++n) {
      sim.step(n);
      double px = 0, py = 0, scale = 0;
      for (int i = 0; i < p.size(); ++i) {
        px += p.mass[i] * p.vx[i];
        py += p.mass[i] * p.vy[i];
        scale += p.mass[i] * (std::abs(p.vx[i]) + std::abs(p.vy[i]));
      }
      ASSERT_LT(std::abs(px) + std::abs(py), 1e-12 * scale) << integ << " step " << n;
      for (int i = 0; i < p.size(); ++i) vmax = std::max(vmax, std::abs(p.vy[i]));
    }
    EXPECT_GT(vmax, 0.02) << integ << ": the field set the disks moving";
  }
}

TEST(CosineRun, LedgerClosesWithTheFieldsWork) {
  // E - E0 + eps R - W_field stays at integration error, and the field's work is what drives the run.
  for (const char* integ : {"gear5", "verlet"}) {
    const RunSpec s = cosine_spec({{"integrator", integ}, {"time", 20.0}, {"time_skip", 5.0}});
    const RunResult r = run_simulation(s);
    ASSERT_EQ(r.status, RunStatus::Ok) << integ << ": " << r.error;
    ASSERT_TRUE(r.summary.energy_balance_residual.has_value()) << integ;
    EXPECT_LT(std::abs(*r.summary.energy_balance_residual), 0.01) << integ;
    EXPECT_LT(r.summary.energy_error_max, s.energy_tol) << integ;
    EXPECT_LT(r.summary.energy_error_max, 0.01) << integ;
    const auto& last = r.snapshots.back();
    EXPECT_GT(last.energy.work, 10.0) << integ << ": the field did work";
    EXPECT_GT(last.energy.dissipated, 0.5 * last.energy.work) << integ << ": ruptures took most of it";
  }
}

TEST(CosineRun, FlowFollowsTheForceWithTheCosineProfile) {
  const RunSpec s = cosine_spec(nlohmann::json::object());
  const RunResult r = run_simulation(s);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.error;
  EXPECT_GT(r.summary.V_mean, 0.1) << "V > 0 for F > 0";
  for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
    const auto& snap = r.snapshots[k];
    EXPECT_EQ(snap.force, s.force_amplitude);
    if (!snap.has_window) continue;
    EXPECT_GT(snap.window_V, 0.1) << "snapshot " << k;
    // v_y ~ V cos(2 pi x / L): positive near x = 0 and L, negative near L/2.
    EXPECT_GT(snap.window_v_y[0], 0.0) << "snapshot " << k;
    EXPECT_GT(snap.window_v_y[9], 0.0) << "snapshot " << k;
    EXPECT_LT(snap.window_v_y[4], 0.0) << "snapshot " << k;
    EXPECT_LT(snap.window_v_y[5], 0.0) << "snapshot " << k;
  }
  // The windows tile [time_skip, time], the steps V_mean averages over (but the one at time_skip).
  double window_mean = 0;
  int windows = 0;
  for (const auto& snap : r.snapshots) {
    if (!snap.has_window) continue;
    window_mean += snap.window_V;
    ++windows;
  }
  ASSERT_EQ(windows, s.snapshots - 1);
  EXPECT_NEAR(window_mean / windows, r.summary.V_mean, 1e-3 * r.summary.V_mean);
  // The measured rates as the contract defines them.
  EXPECT_DOUBLE_EQ(r.summary.rupture_rate, r.summary.ruptures / (s.strain - s.strain_skip));
  ASSERT_TRUE(r.summary.nu_flow.has_value());
  EXPECT_DOUBLE_EQ(*r.summary.nu_flow, r.summary.rupture_rate / (r.N * 4.0 * r.summary.V_mean / s.L));

  // Without the force the noise alone makes no flow.
  const RunResult still = run_simulation(cosine_spec({{"force_amplitude", 0.0}}));
  ASSERT_EQ(still.status, RunStatus::Ok) << still.error;
  EXPECT_LT(std::abs(still.summary.V_mean), 0.1 * r.summary.V_mean) << "no force, no flow";
}

TEST(CosineRun, RampToZeroArrestsAndALargeFixedForceDoesNot) {
  // eps 0.1: at eps 0.05 a box this small keeps rupturing now and then until F has reached 0.
  const RunSpec ramp = cosine_spec({{"eps", 0.1}, {"force_start", 0.2}, {"force_amplitude", 0.0}, {"ramp_time", 100.0},
                                    {"time", 200.0}, {"time_skip", 0.0}, {"arrest_window", 5.0}, {"snapshots", 25}});
  const RunResult r = run_simulation(ramp);
  ASSERT_EQ(r.status, RunStatus::Ok) << r.error;
  const auto& a = r.summary.arrest;
  ASSERT_TRUE(a.arrested);
  ASSERT_TRUE(a.time.has_value() && a.force.has_value());
  EXPECT_GT(*a.time, 0.0) << "it flowed first";
  EXPECT_LT(*a.time, ramp.strain);
  EXPECT_GT(*a.force, 0.0);
  EXPECT_LT(*a.force, 0.2);
  EXPECT_DOUBLE_EQ(*a.force, field_force_at(ramp, *a.time));
  // No rupture in (t_a, t_a + arrest_window]: the snapshots in that interval all count the same ruptures.
  std::int64_t seen = -1;
  for (const auto& snap : r.snapshots) {
    if (snap.time <= *a.time || snap.time > *a.time + ramp.arrest_window) continue;
    if (seen >= 0) {
      EXPECT_EQ(snap.ruptures, seen) << "t = " << snap.time;
    }
    seen = snap.ruptures;
  }
  // Before t_a it flowed: ruptures at the start of the ramp.
  EXPECT_GT(r.snapshots[1].ruptures, 0);

  const RunResult fixed = run_simulation(cosine_spec({{"time", 60.0}, {"arrest_window", 5.0}}));
  ASSERT_EQ(fixed.status, RunStatus::Ok) << fixed.error;
  EXPECT_FALSE(fixed.summary.arrest.arrested);
  EXPECT_FALSE(fixed.summary.arrest.time.has_value());
  const auto j = to_json(fixed);
  EXPECT_TRUE(j["summary"]["arrest"]["time"].is_null());
  EXPECT_TRUE(j["summary"]["arrest"]["force"].is_null());
}

TEST(CosineRun, SameSeedIsBitIdentical) {
  for (const char* integ : {"gear5", "verlet"}) {
    const RunSpec s = cosine_spec({{"integrator", integ}, {"time", 5.0}, {"time_skip", 1.0}, {"force_start", 0.4},
                                   {"ramp_time", 4.0}});
    const auto a = without_timings(run_simulation(s));
    ASSERT_EQ(a["status"], "ok") << integ;
    EXPECT_EQ(a.dump(), without_timings(run_simulation(s)).dump()) << integ;
    RunSpec other = s;
    other.seed += 1;
    EXPECT_NE(a["snapshots"].dump(), without_timings(run_simulation(other))["snapshots"].dump()) << integ;
  }
}

TEST(CosineRun, ResultHoldsTheCosineFieldsOnly) {
  const auto j = to_json(run_simulation(cosine_spec({{"time", 5.0}, {"time_skip", 1.0}})));
  ASSERT_EQ(j["status"], "ok");
  for (const auto& snap : j["snapshots"]) {
    EXPECT_FALSE(snap.contains("strain"));
    for (const char* key : {"time", "force", "V", "stress", "stripes", "bridges", "ruptures"})
      EXPECT_TRUE(snap.contains(key)) << key;
    EXPECT_TRUE(snap["energy"].contains("work_field"));
    EXPECT_FALSE(snap["energy"].contains("work_shear"));
    if (snap.contains("window")) {
      EXPECT_TRUE(snap["window"].contains("V"));
    }
  }
  EXPECT_TRUE(j["snapshots"][1].contains("window"));
  const auto& m = j["summary"];
  EXPECT_FALSE(m.contains("nu_measured"));
  for (const char* key : {"stress_mean", "window_stress_mean", "ruptures", "rupture_rate", "V_mean", "nu_flow",
                          "bridges_mean", "energy_balance_residual", "energy_error_max", "arrest"})
    EXPECT_TRUE(m.contains(key)) << key;
  EXPECT_TRUE(m["arrest"].contains("arrested"));
}
