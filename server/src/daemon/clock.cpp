#include "daemon/clock.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>

#include <nlohmann/json.hpp>

namespace wetgran::server {

namespace {

// Set once by freeze_clocks, before the threads that read the clocks start.
std::atomic<bool> frozen{false};
double frozen_seconds = 0;
const std::chrono::steady_clock::time_point frozen_steady{};

}  // namespace

double now_seconds() {
  using namespace std::chrono;
  if (frozen.load(std::memory_order_acquire)) return frozen_seconds;
  return duration<double>(system_clock::now().time_since_epoch()).count();
}

std::chrono::system_clock::time_point system_now() {
  using namespace std::chrono;
  if (!frozen.load(std::memory_order_acquire)) return system_clock::now();
  return system_clock::time_point(duration_cast<system_clock::duration>(duration<double>(frozen_seconds)));
}

std::chrono::steady_clock::time_point steady_now() {
  return frozen.load(std::memory_order_acquire) ? frozen_steady : std::chrono::steady_clock::now();
}

void freeze_clocks(double unix_seconds) {
  frozen_seconds = unix_seconds;
  frozen.store(true, std::memory_order_release);
}

std::string iso8601(double unix_seconds) {
  const double whole = std::floor(unix_seconds);
  std::time_t t = static_cast<std::time_t>(whole);
  int ms = static_cast<int>((unix_seconds - whole) * 1000.0);
  if (ms > 999) ms = 999;
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

nlohmann::json iso8601_or_null(std::optional<double> unix_seconds) {
  return unix_seconds ? nlohmann::json(iso8601(*unix_seconds)) : nlohmann::json(nullptr);
}

}  // namespace wetgran::server
