// One-line logging to stderr with a level, thread-safe. Every request and every state change gets a line.
#pragma once

#include <atomic>
#include <string>
#include <string_view>

namespace wetgran::server {

enum class LogLevel { Debug = 0, Info = 1, Warn = 2, Error = 3, Off = 4 };

// Parses "debug", "info", "warn", "error", "off"; throws std::invalid_argument otherwise.
LogLevel log_level_from_string(std::string_view s);

class Log {
 public:
  static void set_level(LogLevel level);
  static LogLevel level();
  static bool enabled(LogLevel level) { return level >= level_.load(std::memory_order_relaxed); }
  // Writes "2025-01-01T12:00:00.123Z LEVEL message\n" in one write(2).
  static void write(LogLevel level, std::string_view message);

  static void debug(std::string_view m) { if (enabled(LogLevel::Debug)) write(LogLevel::Debug, m); }
  static void info(std::string_view m) { if (enabled(LogLevel::Info)) write(LogLevel::Info, m); }
  static void warn(std::string_view m) { if (enabled(LogLevel::Warn)) write(LogLevel::Warn, m); }
  static void error(std::string_view m) { if (enabled(LogLevel::Error)) write(LogLevel::Error, m); }

 private:
  static std::atomic<LogLevel> level_;
};

}  // namespace wetgran::server
