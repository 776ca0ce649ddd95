#include "checkpoint_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "wetgran/run/run_cost.h"
#include "wetgran/support/atomic_file.h"

CheckpointFileRead read_checkpoint_file(const std::string& path, std::uint64_t max_bytes) {
  CheckpointFileRead out;
  // O_NONBLOCK: a pipe without a writer must not block the run's start. Every check is made on the opened file.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) {
    if (errno != ENOENT) out.problem = std::string("it cannot be opened (") + std::strerror(errno) + ")";
    return out;
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    out.problem = std::string("it cannot be examined (") + std::strerror(errno) + ")";
  } else if (S_ISDIR(st.st_mode)) {
    out.problem = "it is a directory";
  } else if (!S_ISREG(st.st_mode)) {
    out.problem = "it is not a regular file (a device, a pipe or a socket)";
  } else if (static_cast<std::uint64_t>(st.st_size) > max_bytes) {
    out.problem = "it is " + std::to_string(st.st_size) + " bytes, more than a checkpoint of this run can be (" +
                  std::to_string(max_bytes) + ")";
  }
  if (!out.problem.empty()) return out;
  std::string bytes(static_cast<std::size_t>(st.st_size), '\0');
  std::size_t got = 0;
  for (;;) {
    if (got == bytes.size()) {
      if (bytes.size() > max_bytes) break;
      bytes.resize(std::min<std::uint64_t>(max_bytes + 1, bytes.size() + (1 << 16)));  // the file grew
    }
    const ssize_t n = ::read(fd, bytes.data() + got, bytes.size() - got);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) {
      out.problem = std::string("it cannot be read (") + std::strerror(errno) + ")";
      return out;
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  if (got > max_bytes) {
    out.problem = "it grew past " + std::to_string(max_bytes) + " bytes, more than a checkpoint of this run can be";
    return out;
  }
  bytes.resize(got);
  out.bytes = std::move(bytes);
  return out;
}

std::uint64_t checkpoint_size_limit(const wetgran::RunSpec& spec) {
  return 4 * static_cast<std::uint64_t>(wetgran::estimate_cost(spec).memory_bytes) + (64ull << 20);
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
