// The step schedule of a run: which steps end the run, start the measuring, take the snapshots and bound the
// first window, from its parameters and time step. The protocol (simulation.cpp) follows it; a continuation
// (simulation_checkpoint.cpp) compares its own with its parent's, since the parent's state holds what the
// parent did on its schedule.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "engine/run_length.h"
#include "wetgran/run/run_spec.h"

namespace wetgran::engine {

struct StepSchedule {
  double time_scale = 1;  // time per unit strain (1/shear_rate, or 1 when unsheared)
  std::int64_t steps_total = 0;
  std::int64_t skip_step = 0;  // the step at strain_skip
  // Snapshots evenly spaced from strain_skip to strain, both included (one snapshot: at strain), in steps.
  std::vector<std::int64_t> snapshot_steps;
  // Steps up to window_from (the first of several snapshots, or strain_skip when there is one snapshot)
  // enter no window, so the windows tile the measured interval.
  std::int64_t window_from = 0;
  // The arrest window in steps, clamped to one step more than the run (a window longer than the run cannot
  // be met: no arrest), which also keeps the cast in range for any dt the validation accepts.
  std::int64_t arrest_window_steps = 1;
};

inline StepSchedule step_schedule(const RunSpec& spec, double dt) {
  StepSchedule s;
  s.time_scale = time_per_strain(spec.shear_rate);
  // The spec's validation keeps this within kMaxSteps (wetgran/run/run_limits.h), far inside int64.
  s.steps_total = static_cast<std::int64_t>(step_count(spec.strain, spec.shear_rate, dt));
  s.skip_step = std::clamp<std::int64_t>(std::llround(spec.strain_skip * s.time_scale / dt), 0, s.steps_total);
  for (int k = 0; k < spec.snapshots; ++k) {
    const double strain = spec.snapshots == 1
                              ? spec.strain
                              : spec.strain_skip + k * (spec.strain - spec.strain_skip) / (spec.snapshots - 1);
    s.snapshot_steps.push_back(std::clamp<std::int64_t>(std::llround(strain * s.time_scale / dt), 1, s.steps_total));
  }
  s.window_from = spec.snapshots == 1 ? s.skip_step : s.snapshot_steps.front();
  s.arrest_window_steps = static_cast<std::int64_t>(
      std::min(steps_for_time(spec.arrest_window, dt), static_cast<double>(s.steps_total) + 1));
  return s;
}

}  // namespace wetgran::engine
