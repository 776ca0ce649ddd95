// The daemon's clocks: wall-clock time as seconds since the Unix epoch and its ISO 8601 form (UTC,
// milliseconds), and a monotonic clock for durations. Every time the daemon records or reports is read
// here, so a run that must be reproducible (the fuzz targets, fuzz/fuzz_daemon.cpp) can freeze them.
#pragma once

#include <chrono>
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace wetgran::server {

double now_seconds();
std::chrono::system_clock::time_point system_now();  // now_seconds() as a time point
std::chrono::steady_clock::time_point steady_now();
// From now on, now_seconds() returns `unix_seconds` and steady_now() one fixed instant (durations are 0).
void freeze_clocks(double unix_seconds);
std::string iso8601(double unix_seconds);                   // "2025-01-01T12:00:00.123Z"
nlohmann::json iso8601_or_null(std::optional<double> unix_seconds);

}  // namespace wetgran::server
