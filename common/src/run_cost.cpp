#include "wetgran/run_cost.h"

#include "engine/packing.h"
#include "engine/run_length.h"
#include "engine/time_step.h"

namespace wetgran {

double resolved_time_step(const RunSpec& s) {
  return engine::time_step_used(s.dt, s.dt_factor, s.C, s.alpha, s.shear_rate);
}

RunCost estimate_cost(const RunSpec& s) {
  RunCost c;
  c.disks = engine::disk_count(s.phi, s.L);
  c.steps = engine::step_count(s.strain, s.shear_rate, resolved_time_step(s));
  c.memory_bytes = 0;
  c.cpu_seconds = 40e-9 * c.disks * c.steps;
  return c;
}

}  // namespace wetgran
