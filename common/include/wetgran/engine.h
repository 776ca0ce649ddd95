// The engine's one entry point. It does no I/O: parameters in, progress callback and result out,
// stop flag checked regularly. wgsim, the daemon's worker pool and the Slurm worker all call it.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

#include "wetgran/checkpoint_error.h"
#include "wetgran/run/run_result.h"
#include "wetgran/run/run_spec.h"

namespace wetgran {

struct Progress {
  double fraction = 0;      // of total strain (or time when unsheared), 0..1
  std::int64_t step = 0, steps_total = 0;
  // Since the start of the run, including the initial packing; summed over the parts of a resumed run.
  double wall_seconds = 0;
};

// The run a longer run extends and the checkpoint of its final state (RunControl::continue_from).
struct Continuation {
  RunSpec parent;
  std::string_view checkpoint;
};

struct RunControl {
  std::function<void(const Progress&)> on_progress;  // called about every 0.5 % of the run; may be empty
  const std::atomic<bool>* stop = nullptr;           // set to true to cancel: result.status = "cancelled"

  // Checkpoints (docs/engine.md, Checkpoints): the run's full state as bytes, handed to on_checkpoint at the
  // end of step `step` -- every checkpoint_every_cpu_seconds of the run's CPU time (all its threads), at every
  // step that is a multiple of checkpoint_every_steps (deterministic), and at the step where the stop flag is seen.
  // 0 turns a trigger off; without on_checkpoint there are none. The bytes are valid during the call only.
  std::function<void(std::int64_t step, std::string_view bytes)> on_checkpoint;
  double checkpoint_every_cpu_seconds = 0;
  std::int64_t checkpoint_every_steps = 0;
  // Continue from these checkpoint bytes instead of starting at step 0; the result is bit-identical to the
  // uninterrupted run's except for the timings and resumed_at_steps. run_simulation throws CheckpointError
  // before running when they do not belong to this run and engine build.
  const std::string* resume_from = nullptr;

  // Extending a run (docs/engine.md, Extending a run): the state after the last step of a run that reaches its
  // end, handed to on_final_checkpoint once (the bytes are valid during the call); a longer run that extends
  // this one (wetgran/run/run_extension.h) continues from it with continue_from. The result is bit-identical to
  // the longer run's from step 0 except for the timings (they add the parent's), resumed_at_steps (it adds the
  // parent's last step) and continued_from. run_simulation throws CheckpointError before running when this
  // run does not extend the parent or the bytes are not the parent's final state. Not used with resume_from.
  std::function<void(std::string_view bytes)> on_final_checkpoint;
  const Continuation* continue_from = nullptr;
};

// Runs one simulation. Validates the spec first (throws ValidationError), then any checkpoint to resume from
// (throws CheckpointError). Numerical failures do not throw: they come back as status "failed" with a reason
// naming the step, the time and the quantity.
// Deterministic: the same spec gives a bit-identical result on the same build.
RunResult run_simulation(const RunSpec& spec, const RunControl& control = {});

}  // namespace wetgran
