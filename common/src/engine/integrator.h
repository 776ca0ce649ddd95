// Integrator interface: one step is predict (positions to t + dt) -> box wrap and forces at the new
// positions -> correct. Gear5 and VelocityVerlet both fit this shape, so the protocol loop is shared.
#pragma once

#include <memory>
#include <string>

#include "engine/particles.h"

namespace wetgran::engine {

class Integrator {
 public:
  virtual ~Integrator() = default;
  // Called once with forces at t = 0 already in p.fx, p.fy.
  virtual void init(Particles& p, double dt) = 0;
  virtual void predict(Particles& p, double dt) = 0;
  virtual void correct(Particles& p, double dt) = 0;
  // Formal order of the global error in positions (what the convergence test checks).
  virtual int order() const = 0;
};

std::unique_ptr<Integrator> make_integrator(const std::string& name);  // "gear5" or "verlet"

}  // namespace wetgran::engine
