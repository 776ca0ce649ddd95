#include "engine/velocity_verlet.h"

namespace wetgran::engine {

void VelocityVerlet::predict(Particles& p, double dt, int begin, int end) {
  const double h = 0.5 * dt;
  for (int i = begin; i < end; ++i) {
    p.vx[i] += h * p.fx[i] * p.inv_mass[i];
    p.vy[i] += h * p.fy[i] * p.inv_mass[i];
    p.x[i] += dt * p.vx[i];
    p.y[i] += dt * p.vy[i];
  }
}

void VelocityVerlet::correct(Particles& p, double dt, int begin, int end) {
  const double h = 0.5 * dt;
  for (int i = begin; i < end; ++i) {
    p.vx[i] += h * p.fx[i] * p.inv_mass[i];
    p.vy[i] += h * p.fy[i] * p.inv_mass[i];
  }
}

}  // namespace wetgran::engine
