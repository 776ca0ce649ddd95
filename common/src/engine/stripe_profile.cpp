#include "engine/stripe_profile.h"

#include <algorithm>

namespace wetgran::engine {

void StripeProfile::add(const Particles& p, const LeesEdwardsBox& box, int begin, int end) {
  const double scale = units::kStripes / box.L();
  // Disks are sorted along x (cell columns), so runs of them share a stripe: sum a run in registers
  // and add it to the stripe once, instead of a load-add-store chain through memory per disk.
  Sums run;
  int k_run = -1;
  auto flush = [&] {
    if (k_run < 0) return;
    Sums& t = s[k_run];
    t.count += run.count;
    t.count_small += run.count_small;
    t.m += run.m;
    t.mcx += run.mcx;
    t.mcy += run.mcy;
    t.mcxcx += run.mcxcx;
    t.mcxcy += run.mcxcy;
    t.mcycy += run.mcycy;
    run = {};
  };
  for (int i = begin; i < end; ++i) {
    // The stripe of x, clamped in floating point first: converting a NaN or huge double to int is undefined.
    const double u = p.x[i] * scale;
    const int k = u > 0 ? (u < units::kStripes ? static_cast<int>(u) : units::kStripes - 1) : 0;
    if (k != k_run) {
      flush();
      k_run = k;
    }
    const double m = p.mass[i];
    const double cx = p.vx[i], cy = p.vy[i] - box.ideal_vy(p.x[i]);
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
}

void StripeProfile::merge(const StripeProfile& o) {
  for (int k = 0; k < units::kStripes; ++k) {
    Sums& t = s[k];
    const Sums& u = o.s[k];
    t.count += u.count;
    t.count_small += u.count_small;
    t.m += u.m;
    t.mcx += u.mcx;
    t.mcy += u.mcy;
    t.mcxcx += u.mcxcx;
    t.mcxcy += u.mcxcy;
    t.mcycy += u.mcycy;
  }
}

double StripeProfile::kin_xx() const {
  double v = 0;
  for (const auto& t : s) v += t.m > 0 ? t.mcxcx - t.mcx * t.mcx / t.m : 0;
  return v;
}
double StripeProfile::kin_xy() const {
  double v = 0;
  for (const auto& t : s) v += t.m > 0 ? t.mcxcy - t.mcx * t.mcy / t.m : 0;
  return v;
}
double StripeProfile::kin_yy() const {
  double v = 0;
  for (const auto& t : s) v += t.m > 0 ? t.mcycy - t.mcy * t.mcy / t.m : 0;
  return v;
}
double StripeProfile::ideal_xy() const {
  double v = 0;
  for (const auto& t : s) v += t.mcxcy;
  return v;
}
double StripeProfile::peculiar_kinetic_energy() const {
  double v = 0;
  for (const auto& t : s) v += 0.5 * (t.mcxcx + t.mcycy);
  return v;
}

double StripeProfile::stripe_vy(const LeesEdwardsBox& box, int k) const {
  const double xk = (k + 0.5) * box.L() / units::kStripes;
  const auto& t = s[k];
  return box.ideal_vy(xk) + (t.m > 0 ? t.mcy / t.m : 0.0);
}

void StripeProfile::fill(const LeesEdwardsBox& box, Snapshot& snap) const {
  const double area = box.L() * box.L() / units::kStripes;
  for (int k = 0; k < units::kStripes; ++k) {
    const auto& t = s[k];
    snap.v_y[k] = stripe_vy(box, k);
    snap.density[k] = t.count / area;
    snap.density_small[k] = t.count_small / area;
    snap.density_large[k] = (t.count - t.count_small) / area;
    const double thermal = t.m > 0 ? (t.mcxcx + t.mcycy) - (t.mcx * t.mcx + t.mcy * t.mcy) / t.m : 0.0;
    snap.temperature[k] = t.count > 0 ? thermal / (2.0 * t.count) : 0.0;
  }
  snap.has_profiles = true;
}

}  // namespace wetgran::engine
