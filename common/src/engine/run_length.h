// How long a run is: the time per unit strain and the number of steps of the protocol. Unsheared runs
// (shear_rate = 0) read strain as a time in tau. The engine's schedule and the cost model both use these.
#pragma once

#include <algorithm>
#include <cmath>

namespace wetgran::engine {

// tau per unit strain: 1/shear_rate, or 1 when unsheared.
inline double time_per_strain(double shear_rate) { return shear_rate > 0 ? 1.0 / shear_rate : 1.0; }

// Steps that cover the time t at time step dt: ceil(t / dt), less 1e-9 so that a t that is a whole number
// of steps up to round-off is not rounded up by one, and at least 1. A double: the caller checks its range.
inline double steps_for_time(double t, double dt) { return std::max(1.0, std::ceil(t / dt - 1e-9)); }

// Steps to reach `strain` at time step dt.
inline double step_count(double strain, double shear_rate, double dt) {
  return steps_for_time(strain * time_per_strain(shear_rate), dt);
}

}  // namespace wetgran::engine
