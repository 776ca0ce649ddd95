#include "exec/worker_program.h"

#include <unistd.h>

#include <cstdlib>
#include <sstream>

namespace wetgran::server {

namespace fs = std::filesystem;

namespace {

bool executable_file(const fs::path& p) {
  std::error_code ec;
  return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
}

}  // namespace

std::optional<std::string> worker_program_problem(const fs::path& program) {
  const std::string text = program.string();
  if (text.empty()) return "the worker program is not set";
  if (text.find('/') != std::string::npos) {
    std::error_code ec;
    if (!fs::exists(program, ec)) return "the worker program " + text + " does not exist";
    if (!fs::is_regular_file(program, ec)) return "the worker program " + text + " is not a regular file";
    if (::access(program.c_str(), X_OK) != 0) return "the worker program " + text + " is not executable";
    return std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  for (std::string dir; std::getline(dirs, dir, ':');)
    if (executable_file(fs::path(dir.empty() ? "." : dir) / program)) return std::nullopt;
  return "the worker program " + text + " is not an executable in any directory of PATH";
}

}  // namespace wetgran::server
