#include "engine/integrator.h"

#include <stdexcept>

#include "engine/gear5.h"
#include "engine/velocity_verlet.h"

namespace wetgran::engine {

std::unique_ptr<Integrator> make_integrator(const std::string& name) {
  if (name == "gear5") return std::make_unique<Gear5>();
  if (name == "verlet") return std::make_unique<VelocityVerlet>();
  throw std::invalid_argument("unknown integrator " + name);
}

}  // namespace wetgran::engine
