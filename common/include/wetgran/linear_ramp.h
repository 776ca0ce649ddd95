// The linear ramp of a protocol's drive: `start` at t = 0 to `end` at t = ramp_time, held at `end` after it;
// `end` throughout when ramp_time is 0. The cosine protocol ramps its force (cosine_force.h), the stress
// protocol its imposed stress (stress_target.h).
#pragma once

namespace wetgran {

inline double linear_ramp(double start, double end, double ramp_time, double t) {
  if (!(ramp_time > 0) || t >= ramp_time) return end;  // exactly, after the ramp
  return start + (end - start) * (t / ramp_time);
}

}  // namespace wetgran
