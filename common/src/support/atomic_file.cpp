#include "wetgran/support/atomic_file.h"

#include <unistd.h>

#include <fstream>
#include <stdexcept>

namespace wetgran::support {

void write_atomically(const std::filesystem::path& path, const std::string& text) {
  // The process id keeps two writers of the same target (a daemon and its worker) off each other's file.
  const std::filesystem::path tmp = path.string() + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error("cannot write " + tmp.string());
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
