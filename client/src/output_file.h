// Where a command writes its data: the file of -o FILE (truncated), or the context's stdout. Opening and
// writing failures are UsageErrors naming the file.
#pragma once

#include <fstream>
#include <optional>
#include <ostream>
#include <string>

#include "errors.h"

namespace wgclient {

class OutputFile {
 public:
  OutputFile(const std::optional<std::string>& path, std::ostream& stdout_stream) : path_(path), out_(stdout_stream) {
    if (!path_) return;
    file_.open(*path_, std::ios::binary | std::ios::trunc);
    if (!file_) throw UsageError("-o " + *path_ + ": cannot write it");
  }

  std::ostream& stream() { return path_ ? file_ : out_; }
  // Flushes; throws when the file could not be written.
  void finish() {
    stream().flush();
    if (path_ && !file_) throw UsageError("-o " + *path_ + ": write failed");
  }

 private:
  std::optional<std::string> path_;
  std::ostream& out_;
  std::ofstream file_;
};

}  // namespace wgclient
