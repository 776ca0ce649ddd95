// VelocityVerlet: the symplectic second-order reference integrator (work-precision comparison).
// predict = half kick + drift, correct = half kick with the new forces.
#pragma once

#include "engine/integrator.h"

namespace wetgran::engine {

class VelocityVerlet final : public Integrator {
 public:
  void init(Particles&, double) override {}
  void predict(Particles& p, double dt, int begin, int end) override;
  void correct(Particles& p, double dt, int begin, int end) override;
  using Integrator::correct;
  using Integrator::predict;
  int order() const override { return 2; }
};

}  // namespace wetgran::engine
