#include "checkpoint_file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>

#include "wetgran/support/atomic_file.h"

std::optional<std::string> read_checkpoint_file(const std::string& path, std::string& why) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) {
    why = "no checkpoint at " + path;
    return std::nullopt;
  }
  std::ifstream in(path, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) {
    why = "cannot read " + path;
    return std::nullopt;
  }
  return bytes;
}

void CheckpointFile::write(std::int64_t step, std::string_view bytes) {
  try {
    wetgran::support::write_atomically(path_, std::string(bytes));
    failing_ = false;
  } catch (const std::exception& e) {
    if (!failing_ && step < 0)
      std::fprintf(stderr, "\nwgsim: final checkpoint %s not written (%s): the run cannot be extended from it\n",
                   path_.c_str(), e.what());
    else if (!failing_)
      std::fprintf(stderr, "\nwgsim: checkpoint at step %lld not written (%s); the run goes on\n",
                   static_cast<long long>(step), e.what());
    failing_ = true;
  }
}

void CheckpointFile::remove() const {
  std::error_code ec;
  std::filesystem::remove(path_, ec);
}
