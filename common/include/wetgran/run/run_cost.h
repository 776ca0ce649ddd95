// What a run costs, estimated before it runs: the one cost model (the daemon's admission control and ETAs,
// the Slurm executor's time limits, the API benchmark's synthetic results). The step count and the time
// step come from the engine itself; memory, CPU time and the result's size are fits to measurements on the reference machine
// (docs/engine.md, Cost model).
#pragma once

#include "wetgran/run/run_spec.h"

namespace wetgran {

// The dt the engine will use, in tau: the explicit dt, or the automatic dt x dt_factor.
double resolved_time_step(const RunSpec& s);

struct RunCost {
  double disks = 0;         // N, from the packing rule
  double steps = 0;         // time steps the run takes when it ends "ok" (RunResult.steps)
  double memory_bytes = 0;  // peak resident memory of a process running it (wgsim), including the result
  double cpu_seconds = 0;   // on one core of the reference machine, packing included
  // The result's JSON text as wgsim writes it (result.json), frame included, and the frame's part of it.
  double result_bytes = 0, frame_bytes = 0;
};

// s must be valid (RunSpec::validate); then every member is finite.
RunCost estimate_cost(const RunSpec& s);

}  // namespace wetgran
