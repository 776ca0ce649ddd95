// Numbers as the human-readable output of wgsim and wgclient prints them: significant digits, a value
// with its uncertainty, durations, and JSON values as table cells. The one place these formats live.
#pragma once

#include <nlohmann/json.hpp>
#include <string>

namespace wetgran::report {

// %.{digits}g; "-" for NaN or a JSON value that is not a number (null, missing), "inf"/"-inf" for infinities.
std::string sig(double v, int digits = 4);
std::string sig(const nlohmann::json& v, int digits = 4);

// "0.0912 ± 0.0031": the error rounded to two significant digits, the value to the same decimal place
// ("12350 ± 570" when that place is left of the point; "(1.230 ± 0.040)e-05" with one exponent for both
// when the larger of the two is below 1e-4 or from 1e6 on). A zero error prints "± 0", an infinite one
// "± inf", a NaN or missing error the value alone (4 significant digits), a NaN or missing value "-".
// A negative error is taken by its magnitude.
std::string value_err(double value, double err);
std::string value_err(const nlohmann::json& value, const nlohmann::json& err);

// "16ms", "0.4s", "12s", "3m05s", "2h04m", "3d02h"; "-" for a missing, negative or non-finite value.
std::string duration(double seconds);
std::string duration(const nlohmann::json& seconds);

// The shortest text that reads back as the same double (CSV cells); "" for null; strings as they are.
std::string cell(const nlohmann::json& v);
// The same for a number: "" for NaN (a null in the documents), integers without a decimal point.
std::string cell(double v);
std::string cell(long v);
inline std::string cell(int v) { return cell(static_cast<long>(v)); }

// "SHEAR_RATE [1/tau]": a table header with its unit (units.h).
std::string with_unit(const std::string& header, const std::string& unit);

// Appends `item` to `out`, with `sep` in between when `out` is not empty.
void append_item(std::string& out, const std::string& sep, const std::string& item);

}  // namespace wetgran::report
