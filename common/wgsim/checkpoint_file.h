// wgsim's checkpoint files (--checkpoint, --resume; docs/engine.md, Checkpoints): the engine's checkpoint
// bytes kept in a file, written atomically (a temporary file renamed over the previous checkpoint, so a
// crash while writing leaves that one intact).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

// The checkpoint in `path`, or none when it cannot be read; `why` then says why.
std::optional<std::string> read_checkpoint_file(const std::string& path, std::string& why);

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
