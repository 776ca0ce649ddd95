// The cosine protocol's driving force: every disk i feels F(t) cos(2 pi x_i / L) along y (F in F_c per
// disk, the same for small and large disks). F(t) is the fixed force_amplitude, or with ramp_time > 0 a
// linear ramp from force_start at t = 0 to force_amplitude at t = ramp_time, held after it.
#pragma once

#include "wetgran/run_spec.h"

namespace wetgran {

inline double field_force_at(const RunSpec& s, double t) {
  if (!(s.ramp_time > 0) || t >= s.ramp_time) return s.force_amplitude;  // exactly, after the ramp
  return s.force_start + (s.force_amplitude - s.force_start) * (t / s.ramp_time);
}

}  // namespace wetgran
