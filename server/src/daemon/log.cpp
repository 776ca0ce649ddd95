#include "daemon/log.h"

#include <unistd.h>

#include <stdexcept>

#include "daemon/clock.h"

namespace wetgran::server {

std::atomic<LogLevel> Log::level_{LogLevel::Info};

LogLevel log_level_from_string(std::string_view s) {
  if (s == "debug") return LogLevel::Debug;
  if (s == "info") return LogLevel::Info;
  if (s == "warn" || s == "warning") return LogLevel::Warn;
  if (s == "error") return LogLevel::Error;
  if (s == "off") return LogLevel::Off;
  throw std::invalid_argument("unknown log level '" + std::string(s) + "' (allowed: debug, info, warn, error, off)");
}

void Log::set_level(LogLevel level) { level_.store(level); }
LogLevel Log::level() { return level_.load(); }

void Log::write(LogLevel level, std::string_view message) {
  static constexpr const char* names[] = {"DEBUG", "INFO ", "WARN ", "ERROR", "OFF  "};
  std::string line = iso8601(now_seconds());
  line += ' ';
  line += names[static_cast<int>(level)];
  line += ' ';
  line += message;
  line += '\n';
  // One write(2) per line: lines from different threads never interleave.
  const char* p = line.data();
  std::size_t left = line.size();
  while (left > 0) {
    const ssize_t n = ::write(STDERR_FILENO, p, left);
    if (n <= 0) break;
    p += n;
    left -= static_cast<std::size_t>(n);
  }
}

}  // namespace wetgran::server
