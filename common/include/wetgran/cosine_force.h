// The cosine protocol's driving force: every disk i feels F(t) cos(2 pi x_i / L) along y (F in F_c per
// disk, the same for small and large disks). F(t) is the fixed force_amplitude, or with ramp_time > 0 a
// linear ramp from force_start at t = 0 to force_amplitude at t = ramp_time, held after it (linear_ramp.h).
#pragma once

#include "wetgran/linear_ramp.h"
#include "wetgran/run/run_spec.h"

namespace wetgran {

inline double field_force_at(const RunSpec& s, double t) {
  return linear_ramp(s.force_start, s.force_amplitude, s.ramp_time, t);
}

}  // namespace wetgran
