// Order of convergence on a smooth problem: two disks held together by their bridge (eps large, so it
// never ruptures) oscillate about the overlap where Hertz repulsion balances F_c. The overlap stays
// positive, so the force is smooth and the methods show their design order.
#include <gtest/gtest.h>

#include <cmath>

#include "hand_made.h"

using wetgran::testing::make_disks;
using wetgran::testing::World;

namespace {

constexpr double kRs = wetgran::units::kRadiusSmall;

// Separation of the two disks at time T, integrated with step dt.
double separation_at(double T, double dt, const std::string& integrator) {
  // Equilibrium overlap delta_s = (F_c / C_ij)^(2/3); start at 1.6 delta_s, at rest.
  const double cij = 1e4 * std::sqrt(kRs * kRs / (2 * kRs));
  const double delta_s = std::pow(1.0 / cij, 2.0 / 3.0);
  const double x0 = 5.0, gap = -1.6 * delta_s;
  World w(make_disks({{x0, 5.0, 0, 0, false}, {x0 + 2 * kRs + gap, 5.0, 0, 0, false}}), 10.0, 0.0, 0.5, dt,
          integrator);
  const auto steps = static_cast<std::int64_t>(std::llround(T / dt));
  w.run(steps);
  EXPECT_EQ(w.ruptures, 0);
  EXPECT_GT(2 * kRs - (w.p.x[1] - w.p.x[0]), 0.0) << "stayed in contact";
  return w.p.x[1] - w.p.x[0];
}

double measured_order(const std::string& integrator, double dt0) {
  const double T = 0.3;  // about two oscillation periods
  const double ref = separation_at(T, dt0 / 64, integrator);
  const double e1 = std::abs(separation_at(T, dt0, integrator) - ref);
  const double e2 = std::abs(separation_at(T, dt0 / 2, integrator) - ref);
  const double e4 = std::abs(separation_at(T, dt0 / 4, integrator) - ref);
  const double p1 = std::log2(e1 / e2), p2 = std::log2(e2 / e4);
  std::printf("%s: errors %.3e %.3e %.3e, orders %.2f %.2f\n", integrator.c_str(), e1, e2, e4, p1, p2);
  return 0.5 * (p1 + p2);
}

}  // namespace

TEST(Integrators, VerletIsSecondOrder) {
  const double p = measured_order("verlet", 0.15 / 40);
  EXPECT_NEAR(p, wetgran::engine::make_integrator("verlet")->order(), 0.25);
}

TEST(Integrators, Gear5MatchesItsDesignOrder) {
  const double p = measured_order("gear5", 0.15 / 25);
  EXPECT_NEAR(p, wetgran::engine::make_integrator("gear5")->order(), 0.4);
}

namespace {
// The textbook step, pass by pass over all disks: predict, wrap, list check, all forces, correct.
void reference_step(World& w, wetgran::engine::Integrator& integ, double dt, std::int64_t n) {
  const int np = w.p.size();
  w.box.set_time(n * dt);
  integ.predict(w.p, dt, 0, np);
  for (int i = 0; i < np; ++i)
    if (const int shift = w.box.wrap(w.p.x[i], w.p.y[i], w.p.vy[i])) w.nl.on_crossing(i, shift, w.box);
  if (w.nl.needs_rebuild(w.p, w.box, n * dt)) w.nl.build(w.p, w.box, n * dt, false);
  w.forces.compute(w.p, w.box, w.nl, false);
  integ.correct(w.p, dt, 0, np);
}
}  // namespace

// Dynamics::step sweeps in blocks (forces of a block's pairs, then its correction) and, with
// predict_next, predicts the next step in the same pass. That only reorders work per disk: a sheared,
// wet system must stay bit-identical to the textbook pass-by-pass step, through boundary crossings,
// list rebuilds and ruptures, for both integrators.
TEST(Integrators, BlockedSweepIsBitIdenticalToPassByPass) {
  for (const std::string integrator : {"gear5", "verlet"}) {
    const double L = 24.0, shear_rate = 0.2, dt = 1e-3;  // N ~ 450: two blocks of 256
    const auto p0 = wetgran::testing::sheared_packing(L, 0.78, shear_rate, 7);
    World ref(p0, L, shear_rate, 0.05, dt, integrator), swept(p0, L, shear_rate, 0.05, dt, integrator);
    ASSERT_GT(ref.p.size(), 256) << "needs more than one block";
    auto integ = wetgran::engine::make_integrator(integrator);
    integ->init(ref.p, dt);  // as Dynamics::start did for `swept` (same forces: same start)
    std::int64_t ruptures = 0;
    for (std::int64_t n = 1; n <= 3000; ++n) {
      reference_step(ref, *integ, dt, n);
      ruptures += swept.dyn.step(swept.p, n, {}, n % 700 != 0 && n != 3000).sums.ruptures;
    }
    EXPECT_GT(ruptures, 0) << integrator;
    EXPECT_GT(swept.nl.builds(), 3) << integrator;
    EXPECT_EQ(ref.p.x, swept.p.x) << integrator;
    EXPECT_EQ(ref.p.vy, swept.p.vy) << integrator;
    EXPECT_EQ(ref.p.fx, swept.p.fx) << integrator;
  }
}

// Predicting the next step in the correction pass (Dynamics::step's predict_next) only reorders work
// per disk: a sheared, wet, re-sorting system stepped that way must stay bit-identical to plain steps,
// through boundary crossings, list rebuilds and ruptures, for both integrators.
TEST(Integrators, FusedPredictionIsBitIdentical) {
  for (const std::string integrator : {"gear5", "verlet"}) {
    const double L = 12.0, shear_rate = 0.2;
    const auto p0 = wetgran::testing::sheared_packing(L, 0.78, shear_rate, 11);
    World plain(p0, L, shear_rate, 0.05, 1e-3, integrator), fused(p0, L, shear_rate, 0.05, 1e-3, integrator);
    plain.dyn.set_resort(true);
    fused.dyn.set_resort(true);
    std::int64_t rebuilds = 0, ruptures = 0;
    for (std::int64_t n = 1; n <= 6000; ++n) {
      const auto a = plain.dyn.step(plain.p, n);
      const auto b = fused.dyn.step(fused.p, n, {}, n % 500 != 0 && n != 6000);  // plain steps now and then
      ASSERT_EQ(a.sums.wxy, b.sums.wxy) << integrator << " step " << n;
      ASSERT_EQ(a.rebuilt, b.rebuilt) << integrator << " step " << n;
      rebuilds += a.rebuilt;
      ruptures += a.sums.ruptures;
    }
    EXPECT_GT(rebuilds, 3) << integrator;
    EXPECT_GT(ruptures, 0) << integrator;
    EXPECT_EQ(plain.p.x, fused.p.x) << integrator;
    EXPECT_EQ(plain.p.y, fused.p.y) << integrator;
    EXPECT_EQ(plain.p.vy, fused.p.vy) << integrator;
  }
}
