// Two-disk analytic checks: elastic collision, bridge formation only on contact, rupture costs eps.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/time_step.h"
#include "hand_made.h"

using wetgran::testing::Disk;
using wetgran::testing::make_disks;
using wetgran::testing::World;

namespace {

constexpr double kL = 20.0;
constexpr double kRs = wetgran::units::kRadiusSmall;

// Two small disks on the x axis, surface gap `gap`, approaching each other with relative speed v.
World head_on(double gap, double v, double eps, double dt, const std::string& integrator = "gear5") {
  const double x0 = 8.0;
  return World(make_disks({{x0, 10.0, 0.5 * v, 0.0, false}, {x0 + 2 * kRs + gap, 10.0, -0.5 * v, 0.0, false}}), kL,
               0.0, eps, dt, integrator);
}

double auto_dt() { return wetgran::engine::auto_time_step(1e4, 1.5, 0.0); }

}  // namespace

TEST(TwoDisks, DryHeadOnCollisionConservesEnergy) {
  for (const std::string integ : {"gear5", "verlet"}) {
    World w = head_on(0.2, 1.0, 0.0, auto_dt(), integ);
    const double e0 = w.kinetic() + w.potential();
    w.run(static_cast<std::int64_t>(1.0 / auto_dt()));  // contact happens and ends within t = 1
    EXPECT_GT(w.p.x[1] - w.p.x[0], 2 * kRs + 0.2) << integ << ": the disks bounced apart";
    EXPECT_NEAR(w.p.vx[1] - w.p.vx[0], 1.0, 1e-3) << integ << ": relative velocity reversed";
    const double e1 = w.kinetic() + w.potential();
    EXPECT_NEAR(e1, e0, 1e-4 * e0) << integ;
  }
}

TEST(TwoDisks, CollisionEnergyErrorShrinksWithDt) {
  // "Integrator precision": the error after a collision falls when dt is halved.
  double prev = 0;
  for (int k = 0; k < 3; ++k) {
    const double dt = auto_dt() / (1 << k);
    World w = head_on(0.2, 1.0, 0.0, dt);
    const double e0 = w.kinetic();
    w.run(static_cast<std::int64_t>(1.0 / dt));
    const double err = std::abs(w.kinetic() - e0);
    if (k > 0) {
      EXPECT_LT(err, 0.5 * prev) << "dt = " << dt;
    }
    prev = err;
  }
}

TEST(TwoDisks, BridgeFormsOnlyOnContact) {
  const double eps = 0.1;
  // At rest with a gap inside s_c but no contact yet: no bridge, no force, no motion.
  World apart(make_disks({{8.0, 10.0, 0, 0, false}, {8.0 + 2 * kRs + 0.5 * eps, 10.0, 0, 0, false}}), kL, 0.0, eps,
              auto_dt());
  apart.run(2000);
  EXPECT_EQ(apart.formations, 0);
  EXPECT_EQ(apart.nl.bridge_count(), 0);
  EXPECT_EQ(apart.p.vx[0], 0.0);
  EXPECT_EQ(apart.p.vx[1], 0.0);

  // Approaching slowly: they touch, a bridge forms and holds them (kinetic energy < eps).
  World slow = head_on(0.05, 0.1, eps, auto_dt());
  slow.run(static_cast<std::int64_t>(5.0 / auto_dt()));
  EXPECT_EQ(slow.formations, 1);
  EXPECT_EQ(slow.ruptures, 0);
  EXPECT_EQ(slow.nl.bridge_count(), 1);
  EXPECT_LT(slow.p.x[1] - slow.p.x[0], 2 * kRs + eps) << "still bound";
}

TEST(TwoDisks, RuptureRemovesExactlyEps) {
  const double eps = 0.05;
  for (int k = 0; k < 3; ++k) {
    const double dt = auto_dt() / (1 << k);
    World w = head_on(0.1, 1.5, eps, dt);
    const double e0 = w.kinetic();
    ASSERT_GT(e0, eps) << "enough energy to escape";
    w.run(static_cast<std::int64_t>(2.0 / dt));
    EXPECT_EQ(w.formations, 1);
    EXPECT_EQ(w.ruptures, 1);
    EXPECT_EQ(w.nl.bridge_count(), 0);
    EXPECT_GT(w.p.x[1] - w.p.x[0], 2 * kRs + eps);
    const double lost = e0 - (w.kinetic() + w.potential());
    const double err = std::abs(lost - eps);
    EXPECT_LT(err, 0.02 * eps) << "dt = " << dt << ": kinetic energy lost " << lost;
    // The force switches on at contact and off at s_c inside a step: each switch costs at most about
    // F_c times the distance the disks travel in one step.
    const double v_rel = std::abs(w.p.vx[1] - w.p.vx[0]);
    EXPECT_LT(err, 2.0 * 1.0 * v_rel * dt) << "dt = " << dt << ": error is O(dt)";
  }
}
