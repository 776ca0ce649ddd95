// Numbers, uncertainties and durations as a physicist reads them in a terminal.
#pragma once

#include <optional>
#include <string>

#include <nlohmann/json.hpp>

namespace wgclient {

// %.{digits}g, "-" for a non-number (null, missing, NaN).
std::string sig(double v, int digits = 4);
std::string sig(const nlohmann::json& v, int digits = 4);

// "0.0912 ± 0.0031": the error to 2 significant digits, the value to the same decimal place.
// A missing error prints the value alone; a missing value prints "-".
std::string value_err(const nlohmann::json& value, const nlohmann::json& err);
std::string value_err(double value, double err);

// "16ms", "0.4s", "12s", "3m05s", "2h04m", "3d02h"; "-" for a missing value.
std::string duration(double seconds);
std::string duration(const nlohmann::json& seconds);

// "42%", from a fraction in [0, 1].
std::string percent(double fraction);

// The shortest text that reads back as the same double (CSV cells); "" for null; strings as they are.
std::string cell(const nlohmann::json& v);

// Appends `item` to `out`, with `sep` in between when `out` is not empty.
void append_item(std::string& out, const std::string& sep, const std::string& item);

// j[key] as a double, if it is a number.
std::optional<double> number_at(const nlohmann::json& j, const char* key);

}  // namespace wgclient
