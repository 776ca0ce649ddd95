// The stress protocol's imposed shear stress sigma_target(t) (F_c/D, the sign convention of units.h: the
// sigma_xy a shear run reports, positive in steady shear): the fixed `stress` (RunSpec::stress_target), or
// with ramp_time > 0 a linear ramp from stress_start at t = 0 to `stress` at t = ramp_time, held after it
// (linear_ramp.h).
#pragma once

#include "wetgran/linear_ramp.h"
#include "wetgran/run/run_spec.h"

namespace wetgran {

inline double stress_target_at(const RunSpec& s, double t) {
  return linear_ramp(s.stress_start, s.stress_target, s.ramp_time, t);
}

}  // namespace wetgran
