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
  // Disks [begin, end): the step is done in cache-sized blocks so that wrapping, the neighbour-list
  // check and the stripe sums touch a block while it is still in cache.
  virtual void predict(Particles& p, double dt, int begin, int end) = 0;
  virtual void correct(Particles& p, double dt, int begin, int end) = 0;
  void predict(Particles& p, double dt) { predict(p, dt, 0, p.size()); }
  void correct(Particles& p, double dt) { correct(p, dt, 0, p.size()); }
  // Formal order of the global error in positions (what the convergence test checks).
  virtual int order() const = 0;
};

std::unique_ptr<Integrator> make_integrator(const std::string& name);  // "gear5" or "verlet"

}  // namespace wetgran::engine
