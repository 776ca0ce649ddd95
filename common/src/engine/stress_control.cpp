#include "engine/stress_control.h"

#include "wetgran/stress_target.h"

namespace wetgran::engine {

double StressControl::advance(double t, double sigma_xy, double dt) {
  const double before = rate_;
  const double e = stress_target_at(spec_, t) - sigma_xy;
  integral_ += dt * e / spec_.stress_inertia;
  rate_ = integral_ + e / spec_.stress_damping;
  strain_ += dt * rate_;
  return rate_ - before;
}

void StressControl::kick(Particles& p, double d) const {
  if (d == 0) return;
  const double half_L = 0.5 * spec_.L;
  for (int i = 0; i < p.size(); ++i) p.vy[i] += d * (p.x[i] - half_L);
}

}  // namespace wetgran::engine
