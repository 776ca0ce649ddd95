// Lees-Edwards geometry: list-based forces against a brute-force sum over explicit images, crossings,
// and momentum conservation along the gradient.
#include <gtest/gtest.h>

#include <cmath>

#include "engine/packing.h"
#include "engine/random.h"
#include "hand_made.h"

using namespace wetgran;
using wetgran::testing::World;

namespace {

struct BruteForces {
  std::vector<double> fx, fy;
};

// Every image (k, m) of every disk j: x_j + k L, y_j + k Delta + m L. Wet: touching pairs attract with
// F_c (a fresh list has no bridges yet, so the first evaluation forms exactly the touching ones).
BruteForces brute_force(const engine::Particles& p, double L, double offset, bool wet, double C) {
  const int n = p.size();
  BruteForces b{std::vector<double>(n, 0.0), std::vector<double>(n, 0.0)};
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      if (i == j) continue;
      for (int k = -1; k <= 1; ++k) {
        for (int m = -2; m <= 2; ++m) {
          const double dx = p.x[j] + k * L - p.x[i];
          const double dy = p.y[j] + k * offset + m * L - p.y[i];
          const double r = std::hypot(dx, dy), contact = p.radius[i] + p.radius[j];
          if (r > contact) continue;
          const double cij = C * std::sqrt(p.radius[i] * p.radius[j] / contact);
          const double f = cij * std::pow(contact - r, 1.5) - (wet ? 1.0 : 0.0);  // on j along i->j
          b.fx[i] -= f * dx / r;
          b.fy[i] -= f * dy / r;
        }
      }
    }
  }
  return b;
}

engine::Particles random_packing(double L, double phi, std::uint64_t seed) {
  engine::Particles p;
  engine::Random rng(seed);
  engine::pack_disks(p, L, phi, rng);
  // Squeeze the packing a little so that many pairs overlap, including across the boundaries.
  for (int i = 0; i < p.size(); ++i) p.radius[i] *= 1.03;
  return p;
}

}  // namespace

TEST(LeesEdwards, ListForcesEqualBruteForceImagesAtSeveralOffsets) {
  const double L = 9.0;
  for (bool wet : {false, true}) {
    for (double offset : {0.0, 0.37, 2.9, 4.5, 8.1}) {
      engine::Particles p = random_packing(L, 0.8, 7);
      const double shear_rate = 0.1;
      engine::LeesEdwardsBox box(L, shear_rate);
      box.set_time(offset / (shear_rate * L));
      ASSERT_NEAR(box.offset(), offset, 1e-12);
      engine::NeighborList nl(wet ? 0.05 : 0.0, 0.3, units::kRadiusLarge * 1.03);
      engine::PairForces forces(
          engine::HertzRepulsion(1e4, 1.5, units::kRadiusSmall * 1.03, units::kRadiusLarge * 1.03),
          engine::CapillaryBridge{1.0, 0.05}, wet);
      nl.build(p, box, 0.0, false);
      forces.compute(p, box, nl, false);
      const BruteForces b = brute_force(p, L, offset, wet, 1e4);
      double fmax = 0;
      for (int i = 0; i < p.size(); ++i) fmax = std::max(fmax, std::hypot(b.fx[i], b.fy[i]));
      ASSERT_GT(fmax, 1.0) << "the configuration has contacts";
      for (int i = 0; i < p.size(); ++i) {
        ASSERT_NEAR(p.fx[i], b.fx[i], 1e-12 * fmax) << "disk " << i << " offset " << offset << " wet " << wet;
        ASSERT_NEAR(p.fy[i], b.fy[i], 1e-12 * fmax) << "disk " << i << " offset " << offset << " wet " << wet;
      }
    }
  }
}

TEST(LeesEdwards, CrossingShiftsYAndVelocity) {
  const double L = 10.0, shear_rate = 0.1, dt = 1e-3;
  World w(wetgran::testing::make_disks({{L - 1e-4, 3.0, 1.0, 0.3, false}}), L, shear_rate, 0.0, dt);
  w.run(1);
  const double t = dt, offset = std::fmod(shear_rate * L * t, L);
  EXPECT_NEAR(w.p.x[0], 1.0 * dt - 1e-4, 1e-12);
  EXPECT_NEAR(w.p.y[0], 3.0 + 0.3 * dt - offset, 1e-12);
  EXPECT_NEAR(w.p.vy[0], 0.3 - shear_rate * L, 1e-12);
  EXPECT_NEAR(w.p.vx[0], 1.0, 1e-12);
  // And back through x = 0 undoes it.
  World back(wetgran::testing::make_disks({{1e-4, 3.0, -1.0, 0.3, false}}), L, shear_rate, 0.0, dt);
  back.run(1);
  EXPECT_NEAR(back.p.x[0], L - 1.0 * dt + 1e-4, 1e-12);
  EXPECT_NEAR(back.p.y[0], 3.0 + 0.3 * dt + offset, 1e-12);
  EXPECT_NEAR(back.p.vy[0], 0.3 + shear_rate * L, 1e-12);
}

TEST(LeesEdwards, MomentumAlongGradientIsConservedUnderShear) {
  const double L = 12.0, shear_rate = 0.2;
  World w(wetgran::testing::sheared_packing(L, 0.75, shear_rate, 3), L, shear_rate, 0.05, 1e-3);
  auto px = [&] {
    double s = 0;
    for (int i = 0; i < w.p.size(); ++i) s += w.p.mass[i] * w.p.vx[i];
    return s;
  };
  const double px0 = px();
  w.run(20000);  // strain 4: many crossings, bridges, ruptures
  EXPECT_GT(w.ruptures, 10);
  EXPECT_NEAR(px(), px0, 1e-10);
}
