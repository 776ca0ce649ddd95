// The cost model: the engine's own time step and step count, disks from the packing rule, costs that
// grow with what makes a run bigger. (Memory against a real process: test_wgsim_cli.cpp.)
#include <gtest/gtest.h>

#include <cmath>

#include "engine/packing.h"
#include "wetgran/engine.h"
#include "wetgran/run/run_cost.h"

using namespace wetgran;

TEST(RunCost, StepsAndDtAreWhatTheEngineUses) {
  RunSpec a;
  a.L = 8;
  a.strain = 0.3;
  a.strain_skip = 0.1;
  a.snapshots = 5;
  a.shear_rate = 0.1;
  RunSpec b = a;  // explicit dt, verlet
  b.dt = 2.3e-3;
  b.integrator = Integrator::Verlet;
  RunSpec c = a;  // unsheared: strain is a time
  c.shear_rate = 0;
  c.strain = 2.0;
  c.dt_factor = 0.37;
  RunSpec e = a;  // a time that is a whole number of steps up to round-off
  e.dt = 1e-3;
  e.strain = 0.2;
  for (const RunSpec& s : {a, b, c, e}) {
    const RunResult r = run_simulation(s);
    ASSERT_EQ(r.status, wetgran::RunStatus::Ok) << r.error;
    const RunCost cost = estimate_cost(s);
    EXPECT_EQ(cost.steps, static_cast<double>(r.steps));
    EXPECT_EQ(resolved_time_step(s), r.dt);
    EXPECT_EQ(cost.disks, r.N);
  }
}

TEST(RunCost, DisksFollowThePackingRule) {
  RunSpec s;
  for (double L : {5.0, 20.0, 333.0, 2000.0}) {
    s.L = L;
    EXPECT_EQ(estimate_cost(s).disks, engine::disk_count(s.phi, L));
  }
  EXPECT_NEAR(estimate_cost(s).disks, s.phi * s.L * s.L / units::kMeanDiskArea, 2);
}

TEST(RunCost, GrowsWithBoxStrainAndInverseShearRate) {
  RunSpec s;
  double last_cpu = 0, last_mem = 0;
  for (double L : {5.0, 10.0, 40.0, 200.0, 2000.0}) {
    s.L = L;
    const RunCost c = estimate_cost(s);
    EXPECT_GT(c.cpu_seconds, last_cpu) << L;
    EXPECT_GT(c.memory_bytes, last_mem) << L;
    last_cpu = c.cpu_seconds;
    last_mem = c.memory_bytes;
  }
  s = RunSpec{};
  last_cpu = 0;
  for (double strain : {0.5, 5.0, 50.0, 5000.0}) {
    s.strain = strain;
    s.strain_skip = 0;
    EXPECT_GT(estimate_cost(s).steps, 0);
    EXPECT_GT(estimate_cost(s).cpu_seconds, last_cpu) << strain;
    last_cpu = estimate_cost(s).cpu_seconds;
  }
  s = RunSpec{};
  last_cpu = 0;
  for (double rate : {1.0, 0.1, 0.01, 0.001}) {
    s.shear_rate = rate;
    EXPECT_GT(estimate_cost(s).cpu_seconds, last_cpu) << rate;
    last_cpu = estimate_cost(s).cpu_seconds;
  }
  // More snapshots, profiles and the frame cost memory; the default run a few seconds of CPU.
  RunSpec lean;
  lean.snapshots = 1;
  lean.profiles = false;
  lean.frame = false;
  EXPECT_LT(estimate_cost(lean).memory_bytes, estimate_cost(RunSpec{}).memory_bytes);
  EXPECT_GT(estimate_cost(RunSpec{}).cpu_seconds, 1.0);
  EXPECT_LT(estimate_cost(RunSpec{}).cpu_seconds, 100.0);
}

TEST(RunCost, FiniteOverTheWholeValidBox) {
  RunSpec s;
  s.L = 2000;
  s.phi = 0.9;
  s.snapshots = 100000;
  s.strain = 1e6;
  s.shear_rate = 10;
  s.validate();
  const RunCost c = estimate_cost(s);
  for (double v : {c.disks, c.steps, c.memory_bytes, c.cpu_seconds}) EXPECT_TRUE(std::isfinite(v) && v > 0) << v;
}

// From arrays of 1 MiB (131,072 disks) up, the per-disk arrays sit on whole 2 MiB pages: the estimate adds
// each array's rounding (210 B per disk of gear5 state: 26.25 arrays of N doubles), less than a page each,
// and nothing below.
TEST(RunCost, HugePageRoundingOfLargeBoxes) {
  RunSpec s;
  s.frame = false;
  const auto at = [&](double L) {
    RunSpec t = s;
    t.L = L;
    return estimate_cost(t);
  };
  const RunCost small = at(8);
  // the memory beyond 210 B per disk, relative to the small box
  const auto rounding = [&](const RunCost& c) { return c.memory_bytes - small.memory_bytes - 210.0 * (c.disks - small.disks); };
  const RunCost mid = at(200), big = at(400);
  ASSERT_LT(8.0 * mid.disks, double(1 << 20));
  ASSERT_GE(8.0 * big.disks, double(1 << 20));
  EXPECT_NEAR(rounding(mid), 0.0, 1e-3);
  EXPECT_GT(rounding(big), 0.0);
  EXPECT_LT(rounding(big), 210.0 / 8.0 * double(2 << 20));
}
