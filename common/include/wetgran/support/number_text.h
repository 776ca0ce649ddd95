// Numbers and JSON values written into texts (canonical texts, ids, error messages).
#pragma once

#include <nlohmann/json.hpp>

#include <cstdio>
#include <string>

namespace wetgran::support {

// %.17g: the text reads back as the same double, so canonical texts and the ids made from them are exact.
inline std::string exact_number(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// A JSON value as text for a message; bytes that are not UTF-8 (a hostile query) print as U+FFFD instead
// of making the message itself fail.
inline std::string shown_json(const nlohmann::json& v) {
  return v.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace);
}

}  // namespace wetgran::support
