// CheckpointError: a checkpoint that cannot continue this run -- corrupt, truncated, of another format or
// engine version, or of another run's parameters (docs/engine.md, Checkpoints). Nothing of it has been used;
// the caller runs from step 0 instead. Thrown by run_simulation (wetgran/engine.h) before any step.
#pragma once

#include <stdexcept>

namespace wetgran {

class CheckpointError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace wetgran
