// Wall-clock time as seconds since the Unix epoch, and its ISO 8601 form (UTC, milliseconds).
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace wetgran::server {

double now_seconds();
std::string iso8601(double unix_seconds);                   // "2025-01-01T12:00:00.123Z"
nlohmann::json iso8601_or_null(std::optional<double> unix_seconds);

}  // namespace wetgran::server
