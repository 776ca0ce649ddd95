#include "engine/cosine_field.h"

#include <cmath>

#include "wetgran/cosine_force.h"
#include "wetgran/units.h"

namespace wetgran::engine {

void CosineField::evaluate(const Particles& p, double t) {
  n_ = p.size();
  cos_.resize(n_);
  f_.resize(n_);
  force_ = field_force_at(spec_, t);
  const double k = 2.0 * units::kPi / spec_.L;
  double sum = 0;
  for (int i = 0; i < n_; ++i) {
    cos_[i] = std::cos(k * p.x[i]);
    sum += cos_[i];
  }
  mean_ = n_ > 0 ? force_ * sum / n_ : 0.0;
  for (int i = 0; i < n_; ++i) f_[i] = force_ * cos_[i] - mean_;
  power_ = 0;
  vcos_ = 0;
}

void CosineField::add_to(Particles& p, int begin, int end) const {
  for (int i = begin; i < end; ++i) p.fy[i] += f_[i];
}

CosineField::Sums CosineField::block_sums(const Particles& p, int begin, int end) const {
  Sums s;
  for (int i = begin; i < end; ++i) {
    s.power += f_[i] * p.vy[i];
    s.vcos += cos_[i] * p.vy[i];
  }
  return s;
}

void CosineField::measure(const Particles& p, int begin, int end) { add(block_sums(p, begin, end)); }

void CosineField::measure(const Particles& p, int begin, int end, Sums& into) const {
  into += block_sums(p, begin, end);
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
