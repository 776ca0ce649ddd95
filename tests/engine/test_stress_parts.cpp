// The parts of a snapshot's stress (docs/result-format.md): kinetic + contact = total, and the bridges'
// part of contact recomputed from the final frame (positions, radii, bridge list, Lees-Edwards offset).
#include <gtest/gtest.h>

#include <cmath>

#include "wetgran/engine.h"
#include "wetgran/units.h"

using namespace wetgran;

namespace {

RunSpec wet_run(double eps) {
  RunSpec s;
  s.phi = 0.8;
  s.eps = eps;
  s.shear_rate = 0.1;
  s.L = 12.0;
  s.strain = 1.0;
  s.strain_skip = 0.5;
  s.snapshots = 5;
  s.frame = true;
  return s;
}

// sigma of the bridges' pull -F_c e_ij on j, from the frame alone (units.h: sigma_xx = Pi_xx, sigma_xy = -Pi_xy).
Stress bridge_stress_from_frame(const Frame& f) {
  double pxx = 0, pxy = 0, pyy = 0;
  const double half = f.L / 2;
  for (const auto& b : f.bridges) {
    double dx = f.x[b[1]] - f.x[b[0]], dy = f.y[b[1]] - f.y[b[0]];
    if (dx > half) {
      dx -= f.L;
      dy -= f.offset;
    } else if (dx < -half) {
      dx += f.L;
      dy += f.offset;
    }
    dy -= f.L * std::round(dy / f.L);
    const double r = std::hypot(dx, dy);
    const double pull = -units::kCapillaryForce / r;
    pxx += pull * dx * dx;
    pxy += pull * dx * dy;
    pyy += pull * dy * dy;
  }
  const double a = 1.0 / (f.L * f.L);
  return {pxx * a, -pxy * a, -pxy * a, pyy * a};
}

}  // namespace

TEST(StressParts, CapillaryPartIsTheBridgesPullRecomputedFromTheFrame) {
  const RunResult r = run_simulation(wet_run(0.05));
  ASSERT_EQ(r.status, RunStatus::Ok) << r.error;
  ASSERT_TRUE(r.frame.has_value());
  ASSERT_GT(r.frame->bridges.size(), 50u);
  // The last snapshot is taken at the last step, the state the frame shows.
  const Snapshot& last = r.snapshots.back();
  ASSERT_EQ(static_cast<std::int64_t>(r.frame->bridges.size()), last.bridges);
  const Stress want = bridge_stress_from_frame(*r.frame);
  const double tol = 1e-9 * std::abs(want.xx);
  EXPECT_NEAR(last.capillary.xx, want.xx, tol);
  EXPECT_NEAR(last.capillary.xy, want.xy, tol);
  EXPECT_NEAR(last.capillary.yx, want.yx, tol);
  EXPECT_NEAR(last.capillary.yy, want.yy, tol);
  // Bridges pull: their part of the pressure is negative, and the repulsive rest is positive.
  EXPECT_LT(last.capillary.xx + last.capillary.yy, 0.0);
  EXPECT_GT(last.contact.xx - last.capillary.xx + last.contact.yy - last.capillary.yy, 0.0);
  for (const Snapshot& s : r.snapshots) {
    EXPECT_DOUBLE_EQ(s.stress.xy, s.kinetic.xy + s.contact.xy);
    EXPECT_LT(s.capillary.xx, 0.0);
  }
}

TEST(StressParts, DryRunHasNoCapillaryPart) {
  const RunResult r = run_simulation(wet_run(0.0));
  ASSERT_EQ(r.status, RunStatus::Ok) << r.error;
  for (const Snapshot& s : r.snapshots) {
    EXPECT_EQ(s.capillary.xx, 0.0);
    EXPECT_EQ(s.capillary.xy, 0.0);
    EXPECT_EQ(s.capillary.yy, 0.0);
  }
}
