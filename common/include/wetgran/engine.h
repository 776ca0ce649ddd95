// The engine's one entry point. It does no I/O: parameters in, progress callback and result out,
// stop flag checked regularly. wgsim, the daemon's worker pool and the Slurm worker all call it.
#pragma once

#include <atomic>
#include <functional>

#include "wetgran/run_result.h"
#include "wetgran/run_spec.h"

namespace wetgran {

struct Progress {
  double fraction = 0;      // of total strain (or time when unsheared), 0..1
  std::int64_t step = 0, steps_total = 0;
  double wall_seconds = 0;  // since the start of the run (including the initial packing)
};

struct RunControl {
  std::function<void(const Progress&)> on_progress;  // called about every 0.5 % of the run; may be empty
  const std::atomic<bool>* stop = nullptr;           // set to true to cancel: result.status = "cancelled"
};

// Runs one simulation. Validates the spec first (throws ValidationError). Numerical failures do not
// throw: they come back as status "failed" with a reason naming the step, the time and the quantity.
// Deterministic: the same spec gives a bit-identical result on the same build.
RunResult run_simulation(const RunSpec& spec, const RunControl& control = {});

}  // namespace wetgran
