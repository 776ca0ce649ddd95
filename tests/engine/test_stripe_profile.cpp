// StripeProfile::add against the plain per-disk loop it stands for: each disk's stripe and terms, runs of
// disks in one stripe summed in disk order and added to the range's own sums for that stripe once, which are
// then added to the profile. The vectorised chunks must give
// exactly these bits, for any range, any run pattern and positions at or beyond the box's edges.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#include "engine/lees_edwards_box.h"
#include "engine/particles.h"
#include "engine/stripe_profile.h"

using namespace wetgran;
using wetgran::engine::kLarge;
using wetgran::engine::kSmall;
using wetgran::engine::LeesEdwardsBox;
using wetgran::engine::Particles;
using wetgran::engine::StripeProfile;

namespace {

// Adds the sums of disks [begin, end), taken one disk at a time into a profile of their own, to r.
void reference(StripeProfile& total, const Particles& p, const LeesEdwardsBox& box, int begin, int end) {
  StripeProfile r;
  const double scale = units::kStripes / box.L();
  StripeProfile::Sums run;
  int k_run = -1;
  auto flush = [&] {
    if (k_run < 0) return;
    r.s[k_run] += run;
    run = {};
  };
  for (int i = begin; i < end; ++i) {
    const double u = p.x[i] * scale;
    const int k = u > 0 ? (u < units::kStripes ? static_cast<int>(u) : units::kStripes - 1) : 0;
    if (k != k_run) {
      flush();
      k_run = k;
    }
    const double m = p.mass[i], cx = p.vx[i], cy = p.vy[i] - box.ideal_vy(p.x[i]);
    run.count += 1;
    run.count_small += p.species[i] == kSmall ? 1 : 0;
    run.m += m;
    run.mcx += m * cx;
    run.mcy += m * cy;
    run.mcxcx += m * cx * cx;
    run.mcxcy += m * cx * cy;
    run.mcycy += m * cy * cy;
  }
  flush();
  total.merge(r);
}

bool same_bits(const StripeProfile& a, const StripeProfile& b) {
  return std::memcmp(a.s.data(), b.s.data(), sizeof(a.s)) == 0;
}

// n disks in runs of random length along x (as after the cell sort), with some disks out of order, on the
// edges, beyond them, or not finite in x.
Particles disks(int n, double L, std::mt19937_64& rng) {
  Particles p;
  p.resize(n);
  std::uniform_real_distribution<double> uni(0.0, 1.0);
  double x = 0;
  for (int i = 0; i < n; ++i) {
    const double r = uni(rng);
    if (r < 0.3) x = std::fmod(x + 0.5 * uni(rng) * L / units::kStripes, L);  // the next disk of a run
    else if (r < 0.95) x = uni(rng) * L;  // a jump to anywhere
    else {
      const double edges[] = {0.0, -0.0, L, std::nextafter(L, 0.0), -1e-9, 1.5 * L, 1e300,
                              std::numeric_limits<double>::quiet_NaN(), L / units::kStripes};
      x = edges[static_cast<int>(uni(rng) * 9) % 9];
    }
    p.x[i] = x;
    p.y[i] = uni(rng) * L;
    p.vx[i] = uni(rng) - 0.5;
    p.vy[i] = 3 * (uni(rng) - 0.5);
    p.species[i] = uni(rng) < 0.5 ? kSmall : kLarge;
    p.mass[i] = p.species[i] == kSmall ? 0.694 : 1.36;
    if (!std::isfinite(x) || x < 0 || x >= L) x = 0;
  }
  return p;
}

}  // namespace

TEST(StripeProfile, AddGivesThePerDiskLoopsBits) {
  std::mt19937_64 rng(12345);
  const double L = 37.5;
  LeesEdwardsBox box(L, 0.03);
  box.set_time(11.0);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + static_cast<int>(rng() % 1000);
    const Particles p = disks(n, L, rng);
    const int begin = static_cast<int>(rng() % n), end = begin + static_cast<int>(rng() % (n - begin + 1));
    // Ranges of every kind: whole, starting inside a chunk of 128, shorter than one chunk, empty; and a
    // second range added to the sums of a first.
    for (auto [b, e] : {std::pair{0, n}, std::pair{begin, end}}) {
      StripeProfile got, want;
      got.add(p, box, b, e);
      reference(want, p, box, b, e);
      EXPECT_TRUE(same_bits(got, want)) << "trial " << trial << ", disks [" << b << ", " << e << ")";
    }
    StripeProfile got, want;
    got.add(p, box, 0, begin);
    got.add(p, box, begin, n);
    reference(want, p, box, 0, begin);
    reference(want, p, box, begin, n);
    EXPECT_TRUE(same_bits(got, want)) << "trial " << trial << ", two parts split at " << begin;
  }
}
