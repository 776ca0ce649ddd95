#include "engine/cosine_field.h"

#include "engine/periodic_cosine.h"
#include "engine/summation_order.h"
#include "engine/target_clones.h"
#include "wetgran/cosine_force.h"

namespace wetgran::engine {

namespace {

// The loops below have no branch and are vectorised, compiled for AVX-512, AVX2 and baseline x86-64
// (target_clones); every lane does the scalar expression's operations in its order, with no fused
// multiply-add (-ffp-contract=off on this file, common/CMakeLists.txt), so all three give the same bits.

// c[i] = cos(2 pi x[i] / L) for i in [0, n) (periodic_cosine.h).
WETGRAN_CLONES void cosines(const double* __restrict x, int n, double inv_L, double* __restrict c) {
  for (int i = 0; i < n; ++i) c[i] = periodic_cosine(x[i] * inv_L);
}

// sum_i c[i] in the lanes of summation_order.h.
WETGRAN_CLONES double lane_sum(const double* __restrict c, int n) {
  double lane[kSumLanes] = {};
  int i = 0;
  for (; i + kSumLanes <= n; i += kSumLanes)
    for (int l = 0; l < kSumLanes; ++l) lane[l] += c[i + l];
  for (int l = 0; i < n; ++i, ++l) lane[l] += c[i];
  return reduce_lanes(lane);
}

// fy[i] += F_i' for i in [0, n), each formed where it is added (no array of them).
WETGRAN_CLONES void add_field_forces(const double* __restrict c, int n, double F, double mean,
                                            double* __restrict fy) {
  for (int i = 0; i < n; ++i) fy[i] += field_disk_force(F, c[i], mean);
}

}  // namespace

void CosineField::evaluate(const Particles& p, double t) {
  n_ = p.size();
  cos_.resize(n_);
  force_ = field_force_at(spec_, t);
  cosines(p.x.data(), n_, 1.0 / spec_.L, cos_.data());
  mean_ = n_ > 0 ? force_ * lane_sum(cos_.data(), n_) / n_ : 0.0;
  power_ = 0;
  vcos_ = 0;
}

void CosineField::add_to(Particles& p, int begin, int end) const {
  add_field_forces(cos_.data() + begin, end - begin, force_, mean_, p.fy.data() + begin);
}

CosineField::Sums CosineField::block_sums(const Particles& p, int begin, int end) const {
  Sums s;
  for (int i = begin; i < end; ++i) {
    s.power += disk_force(i) * p.vy[i];
    s.vcos += cos_[i] * p.vy[i];
  }
  return s;
}

void CosineField::measure(const Particles& p, int begin, int end) { add(block_sums(p, begin, end)); }

void CosineField::measure(const Particles& p, int begin, int end, Sums& into) const {
  into = block_sums(p, begin, end);
}

void CosineField::save(StateWriter& w) const {
  w.put(force_);
  w.put(mean_);
  w.put(power_);
  w.put(vcos_);
  w.put(n_);
}

void CosineField::restore(StateReader& r) {
  r.get(force_);
  r.get(mean_);
  r.get(power_);
  r.get(vcos_);
  r.get(n_);
}

}  // namespace wetgran::engine
