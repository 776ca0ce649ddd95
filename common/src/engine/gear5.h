// Gear5: the 6-value (fifth-order) Gear predictor-corrector for m r'' = F(r) (Allen & Tildesley;
// paper §III.A). Nordsieck values q_k = dt^k/k! d^k r/dt^k, k = 0..5; positions and velocities live in
// Particles (x, v = q1/dt), q2..q5 in Particles::extra so that re-sorting permutes them and Lees-Edwards
// crossings leave them unchanged. Corrector coefficients for position-only forces:
// 3/20, 251/360, 1, 11/18, 1/6, 1/60.
#pragma once

#include "engine/integrator.h"

namespace wetgran::engine {

class Gear5 final : public Integrator {
 public:
  void init(Particles& p, double dt) override;
  void predict(Particles& p, double dt, int begin, int end) override;
  void correct(Particles& p, double dt, int begin, int end) override;
  using Integrator::correct;
  using Integrator::predict;
  // Global position error O(dt^5) on smooth problems (tests/engine/test_integrators.cpp measures it);
  // at a force discontinuity (bridge formation, rupture) any integrator drops to O(dt).
  int order() const override { return 5; }
};

}  // namespace wetgran::engine
