// Window averages: every window is one snapshot spacing long and the windows tile the measured interval
// [strain_skip, strain] (docs/result-format.md, Snapshot).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>

#include <nlohmann/json.hpp>

#include "wetgran/engine.h"

using namespace wetgran;

namespace {

RunSpec short_run(int snapshots, double strain_skip) {
  RunSpec s;
  s.phi = 0.78;
  s.eps = 0.05;
  s.shear_rate = 0.1;
  s.L = 10.0;
  s.strain = 1.0;
  s.strain_skip = strain_skip;
  s.snapshots = snapshots;
  s.frame = false;
  return s;
}

// The step of a snapshot, from its time.
std::int64_t step_of(const Snapshot& s, double dt) { return std::llround(s.time / dt); }

}  // namespace

TEST(Window, FirstSnapshotHasNoWindowAndEveryOtherSpansOneSpacing) {
  const RunSpec s = short_run(6, 0.5);
  const RunResult r = run_simulation(s);
  ASSERT_EQ(r.status, wetgran::RunStatus::Ok) << r.error;
  ASSERT_EQ(r.snapshots.size(), 6u);
  // The first snapshot is at strain_skip: a window before it would reach back into the start-up transient.
  EXPECT_NEAR(r.snapshots[0].strain, s.strain_skip, 0.5 * r.dt * s.shear_rate);  // to the nearest step
  EXPECT_FALSE(r.snapshots[0].has_window);
  EXPECT_EQ(r.snapshots[0].window_steps, 0);
  EXPECT_FALSE(to_json(r)["snapshots"][0].contains("window"));
  const double spacing_steps = (s.strain - s.strain_skip) / (s.snapshots - 1) / s.shear_rate / r.dt;
  std::int64_t covered = 0;
  for (std::size_t k = 1; k < r.snapshots.size(); ++k) {
    ASSERT_TRUE(r.snapshots[k].has_window) << "snapshot " << k;
    EXPECT_EQ(r.snapshots[k].window_steps, step_of(r.snapshots[k], r.dt) - step_of(r.snapshots[k - 1], r.dt))
        << "snapshot " << k;
    EXPECT_NEAR(static_cast<double>(r.snapshots[k].window_steps), spacing_steps, 1.0) << "snapshot " << k;
    covered += r.snapshots[k].window_steps;
  }
  // Together the windows cover the measured interval, from the first snapshot to the end of the run.
  EXPECT_EQ(covered, r.steps - step_of(r.snapshots[0], r.dt));
}

TEST(Window, WindowStressMeanIsTheMeanOverTheWindows) {
  const RunResult r = run_simulation(short_run(6, 0.5));
  ASSERT_EQ(r.status, wetgran::RunStatus::Ok) << r.error;
  // The windows one spacing long: those of every snapshot after the first.
  Stress mean;
  int n = 0;
  for (std::size_t k = 1; k < r.snapshots.size(); ++k) {
    const auto& snap = r.snapshots[k];
    mean.xx += snap.window_stress.xx;
    mean.xy += snap.window_stress.xy;
    mean.yy += snap.window_stress.yy;
    ++n;
  }
  ASSERT_EQ(n, 5);
  const auto& m = r.summary.window_stress_mean;
  EXPECT_NEAR(m.xx, mean.xx / n, 1e-12 * std::abs(mean.xx / n));
  EXPECT_NEAR(m.xy, mean.xy / n, 1e-12 * std::abs(mean.xy / n));
  EXPECT_NEAR(m.yy, mean.yy / n, 1e-12 * std::abs(mean.yy / n));
  EXPECT_GT(m.xy, 0.0) << "sigma_xy > 0 under shear";
}

TEST(Window, OneSnapshotAveragesOverTheWholeMeasuredInterval) {
  // The only snapshot is at strain; its window is [strain_skip, strain], not the run from t = 0.
  const RunSpec s = short_run(1, 0.5);
  const RunResult r = run_simulation(s);
  ASSERT_EQ(r.status, wetgran::RunStatus::Ok) << r.error;
  ASSERT_EQ(r.snapshots.size(), 1u);
  const auto& snap = r.snapshots[0];
  ASSERT_TRUE(snap.has_window);
  const std::int64_t skip_step = std::llround(s.strain_skip / s.shear_rate / r.dt);
  EXPECT_EQ(snap.window_steps, r.steps - skip_step);
  EXPECT_EQ(r.summary.window_stress_mean.xy, snap.window_stress.xy);
}

TEST(Window, NoSkipStillLeavesTheFirstSnapshotWithoutAWindow) {
  // strain_skip = 0: the first snapshot is at the first step; the windows start there.
  const RunResult r = run_simulation(short_run(4, 0.0));
  ASSERT_EQ(r.status, wetgran::RunStatus::Ok) << r.error;
  ASSERT_EQ(r.snapshots.size(), 4u);
  EXPECT_FALSE(r.snapshots[0].has_window);
  for (std::size_t k = 1; k < r.snapshots.size(); ++k)
    EXPECT_EQ(r.snapshots[k].window_steps, step_of(r.snapshots[k], r.dt) - step_of(r.snapshots[k - 1], r.dt));
}
