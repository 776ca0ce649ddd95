// wgsim's checkpoint files (--checkpoint, --resume; docs/engine.md, Checkpoints): the engine's checkpoint
// bytes kept in a file, written atomically (a temporary file renamed over the previous checkpoint, so a
// crash while writing leaves that one intact).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

#include "wetgran/run/run_spec.h"

// What is where a checkpoint should be: its bytes; nothing (no file there: the run simply starts from step 0);
// or something that cannot be a checkpoint, which `problem` names without the path: a directory, a device, a
// pipe or a socket, a file larger than `max_bytes`, a file that cannot be opened or read. Nothing larger than
// `max_bytes` is read or allocated.
struct CheckpointFileRead {
  std::optional<std::string> bytes;
  std::string problem;  // empty unless something unusable is there
  bool absent() const { return !bytes && problem.empty(); }
};
CheckpointFileRead read_checkpoint_file(const std::string& path, std::uint64_t max_bytes);

// The most bytes a checkpoint of run `spec` can have: four times the cost model's peak memory of the run plus
// 64 MiB (a checkpoint is a copy of state the run holds in memory, so it is smaller than that memory; the
// factor and the margin cover the model's error on small and large runs).
std::uint64_t checkpoint_size_limit(const wetgran::RunSpec& spec);

// Writes checkpoints to one file. A failed write is reported on stderr and the run goes on (the previous
// checkpoint stays as it was).
class CheckpointFile {
 public:
  explicit CheckpointFile(std::string path) : path_(std::move(path)) {}
  // `step` < 0: the run's final state (--final-checkpoint).
  void write(std::int64_t step, std::string_view bytes);
  // Removes the file (after the run's result was written: the checkpoint has nothing more to give).
  void remove() const;
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  bool failing_ = false;  // the last write failed (reported once until a write succeeds)
};
