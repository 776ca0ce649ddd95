#include "engine/stripe_profile.h"

#include <algorithm>

#include "engine/target_clones.h"

namespace wetgran::engine {

namespace {

// Disks per pass of StripeProfile::add (its terms fit L1).
constexpr int kChunk = 128;

// Each disk's stripe and its terms of the sums: m, m c_x, m c_y, m c_x c_x, m c_x c_y, m c_y c_y.
struct Terms {
  int k[kChunk];
  double m[kChunk], mcx[kChunk], mcy[kChunk], mcxcx[kChunk], mcxcy[kChunk], mcycy[kChunk];
};

// The terms of disks [begin, begin + n), n <= kChunk: one loop with no branch, which the compiler vectorises
// (compiled for AVX-512, AVX2 and baseline x86-64, target_clones; every lane does the scalar expression's
// operations in its order, no fused multiply-add: -ffp-contract=off, common/CMakeLists.txt).
WETGRAN_CLONES void terms(const Particles& p, const LeesEdwardsBox& box_in, double scale, int begin, int n,
                                 Terms& t) {
  const LeesEdwardsBox box = box_in;  // a local copy: nothing written below can change it
  const double* __restrict x = p.x.data() + begin;
  const double* __restrict vx = p.vx.data() + begin;
  const double* __restrict vy = p.vy.data() + begin;
  const double* __restrict mass = p.mass.data() + begin;
  for (int n_i = 0; n_i < n; ++n_i) {
    // The stripe of x, clamped in floating point first (converting a NaN or huge double to int is undefined):
    // 0 for u <= 0 or NaN, kStripes - 1 for u >= kStripes - 1, else u truncated.
    const double u = x[n_i] * scale;
    t.k[n_i] = static_cast<int>(std::min(u > 0 ? u : 0.0, static_cast<double>(units::kStripes - 1)));
    const double m = mass[n_i];
    const double cx = vx[n_i], cy = vy[n_i] - box.ideal_vy(x[n_i]);
    const double mcx = m * cx, mcy = m * cy;
    t.m[n_i] = m;
    t.mcx[n_i] = mcx;
    t.mcy[n_i] = mcy;
    t.mcxcx[n_i] = mcx * cx;
    t.mcxcy[n_i] = mcx * cy;
    t.mcycy[n_i] = mcy * cy;
  }
}

}  // namespace

void StripeProfile::add(const Particles& p, const LeesEdwardsBox& box, int begin, int end) {
  const double scale = units::kStripes / box.L();
  // Disks are sorted along x (cell columns), so runs of them share a stripe: sum a run in registers and add it
  // to the stripe once, instead of a load-add-store chain through memory per disk. The terms are computed
  // first for a chunk of disks, vectorised; then the runs' sums add them disk by disk, in disk order. The
  // counts are integers, exact in any order. The range's sums are kept apart and added to the profile at the
  // end, stripe by stripe, so that adding blocks one by one gives the same bits as merging profiles of single
  // blocks in block order (the threads of a run, simulation.h).
  std::array<Sums, units::kStripes> part{};
  Sums run;
  int k_run = -1, count = 0, count_small = 0;
  auto flush = [&] {
    if (k_run < 0) return;
    run.count = count;
    run.count_small = count_small;
    part[k_run] += run;
    run = {};
    count = count_small = 0;
  };
  Terms t;
  const std::uint8_t* species = p.species.data();
  for (int c = begin; c < end; c += kChunk) {
    const int n = std::min(kChunk, end - c);
    terms(p, box, scale, c, n, t);
    for (int n_i = 0; n_i < n; ++n_i) {
      if (t.k[n_i] != k_run) {
        flush();
        k_run = t.k[n_i];
      }
      count += 1;
      count_small += species[c + n_i] == kSmall ? 1 : 0;
      run.m += t.m[n_i];
      run.mcx += t.mcx[n_i];
      run.mcy += t.mcy[n_i];
      run.mcxcx += t.mcxcx[n_i];
      run.mcxcy += t.mcxcy[n_i];
      run.mcycy += t.mcycy[n_i];
    }
  }
  flush();
  for (int k = 0; k < units::kStripes; ++k) s[k] += part[k];
}

void StripeProfile::merge(const StripeProfile& o) {
  for (int k = 0; k < units::kStripes; ++k) s[k] += o.s[k];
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
