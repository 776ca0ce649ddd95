#include "wetgran/support/atomic_file.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

namespace wetgran::support {

namespace {
// "cannot write FILE (the system's reason)", the reason being the error of the failed write.
std::runtime_error write_error(const std::filesystem::path& file, int err) {
  const std::string reason = err ? " (" + std::string(std::strerror(err)) + ")" : std::string();
  return std::runtime_error("cannot write " + file.string() + reason);
}
}  // namespace

void write_atomically(const std::filesystem::path& path, const std::string& text) {
  // The process id keeps two writers of the same target (a daemon and its worker) off each other's file.
  const std::filesystem::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  {
    errno = 0;
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw write_error(tmp, errno);
    out << text;
    out.flush();
    if (!out) {
      const int err = errno;
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw write_error(tmp, err);
    }
  }
  try {
    std::filesystem::rename(tmp, path);
  } catch (const std::filesystem::filesystem_error&) {
    std::error_code ec;
    std::filesystem::remove(tmp, ec);
    throw;
  }
}

}  // namespace wetgran::support
