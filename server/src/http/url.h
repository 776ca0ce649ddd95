// Request-target parsing: path segments and query parameters, percent-decoded.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace wetgran::server {

// Percent-decodes s ('+' stays '+' in paths; in queries it is a space). nullopt on a malformed escape.
std::optional<std::string> percent_decode(std::string_view s, bool plus_is_space);

struct Target {
  std::string path;                                         // decoded path, "/v1/runs/abc"
  std::vector<std::string> segments;                        // {"v1", "runs", "abc"}
  std::vector<std::pair<std::string, std::string>> query;   // decoded, in order
};

// Throws ApiError(400) on a malformed target (not origin-form, bad escape, NUL byte).
Target parse_target(std::string_view target);

}  // namespace wetgran::server
