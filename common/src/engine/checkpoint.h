// The checkpoint format (docs/engine.md, Checkpoints): the envelope around the engine state that makes
// a checkpoint refuse to continue anything but the run it was taken from. Little-endian, in this order:
//   magic        8 bytes, kCheckpointMagic
//   format       u32, kCheckpointFormat
//   engine       u64 length + bytes: kEngineVersion of the writer
//   run          u64 length + bytes: canonical_string of the run's parameters (run_spec.h)
//   history      u64 count + i64 each: the steps the run was resumed at so far; f64 CPU and f64 wall seconds
//                spent so far (the timings the result adds up; not part of the state); u64 length + bytes:
//                the run id (spec_hash) of the run whose final state this run continued, empty when none
//   state        u64 length + bytes: the Simulation's state (simulation_checkpoint.cpp)
//   crc32        u32: zlib's CRC-32 of every byte before it
// The magic, the format field and the trailing CRC-32 keep their places in every format version, so a
// reader can tell a corrupt file from a file of another format.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "engine/state_stream.h"
#include "wetgran/checkpoint_error.h"
#include "wetgran/run/run_spec.h"

namespace wetgran::engine {

inline constexpr std::string_view kCheckpointMagic{"WGCKPT\r\n", 8};
// Bump when the layout above or the state's encoding changes: checkpoints of another format are refused.
inline constexpr std::uint32_t kCheckpointFormat = 3;

// What a run did before this checkpoint beyond its state: resumes, time spent, the run it continued.
struct CheckpointHistory {
  std::vector<std::int64_t> resumed_at_steps;
  double cpu_seconds = 0, wall_seconds = 0;
  std::string continued_from;
};

// The checkpoint bytes of run `spec` with the state that write_state writes (into the checkpoint's own
// buffer, reserved for state_size_hint bytes: a large state is written once, not copied).
std::string seal_checkpoint(const RunSpec& spec, const CheckpointHistory& history,
                            const std::function<void(StateWriter&)>& write_state, std::size_t state_size_hint = 0);
// The same with the state given as bytes.
std::string seal_checkpoint(const RunSpec& spec, const CheckpointHistory& history, std::string_view state);

struct OpenedCheckpoint {
  CheckpointHistory history;
  std::string_view state;  // into the bytes given to open_checkpoint
};
// Checks a checkpoint and returns its history and state; throws CheckpointError (the message says which
// check failed) when it is empty, truncated, corrupt, of another format or engine version, or of a run with
// other parameters than `spec`.
OpenedCheckpoint open_checkpoint(const RunSpec& spec, std::string_view bytes);

}  // namespace wetgran::engine
