#include "wetgran/report/format.h"

#include <cmath>
#include <cstdio>

namespace wetgran::report {
namespace {

// "-0.000" -> "0.000": a value that rounds to zero has no sign.
std::string unsigned_zero(std::string text) {
  if (text.size() > 1 && text[0] == '-' && text.find_first_not_of("0.", 1) == std::string::npos) text.erase(0, 1);
  return text;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return unsigned_zero(buf);
}

}  // namespace

std::string sig(double v, int digits) {
  if (std::isnan(v)) return "-";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string sig(const nlohmann::json& v, int digits) { return v.is_number() ? sig(v.get<double>(), digits) : "-"; }

std::string value_err(double value, double err) {
  if (std::isnan(value)) return "-";
  if (std::isinf(value)) return sig(value);
  if (std::isnan(err)) return sig(value);
  err = std::abs(err);
  if (std::isinf(err)) return sig(value) + " ± inf";
  if (err == 0) return sig(value) + " ± 0";
  // `place`: the decimal place of the error's second significant digit (2 = hundredths, -1 = tens),
  // one further left when rounding carries the error to three digits (0.0996 -> 0.10).
  int place = 1 - static_cast<int>(std::floor(std::log10(err)));
  if (std::round(err * std::pow(10.0, place)) >= 100) --place;
  const double unit = std::pow(10.0, -place);
  const double err_rounded = std::round(err / unit) * unit;
  const int exponent = static_cast<int>(std::floor(std::log10(std::max(std::abs(value), err_rounded))));
  if (exponent >= 6 || exponent < -4) {
    const double scale = std::pow(10.0, exponent);
    const int decimals = place + exponent;  // >= 1: the error's first digit is at or right of the exponent
    char buf[96];
    std::snprintf(buf, sizeof buf, "(%s ± %s)e%+03d", fixed(value / scale, decimals).c_str(),
                  fixed(err_rounded / scale, decimals).c_str(), exponent);
    return buf;
  }
  if (place > 0) return fixed(value, place) + " ± " + fixed(err_rounded, place);
  return fixed(std::round(value / unit) * unit, 0) + " ± " + fixed(err_rounded, 0);
}

std::string value_err(const nlohmann::json& value, const nlohmann::json& err) {
  if (!value.is_number()) return "-";
  return value_err(value.get<double>(), err.is_number() ? err.get<double>() : NAN);
}

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "-";
  char buf[64];
  if (s < 0.1)
    std::snprintf(buf, sizeof buf, "%.0fms", s * 1000);
  else if (s < 10)
    std::snprintf(buf, sizeof buf, "%.1fs", s);
  else if (s < 60)
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else if (s < 86400)
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else
    std::snprintf(buf, sizeof buf, "%dd%02dh", static_cast<int>(s / 86400), static_cast<int>(s / 3600) % 24);
  return buf;
}

std::string duration(const nlohmann::json& seconds) {
  return seconds.is_number() ? duration(seconds.get<double>()) : "-";
}

std::string cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

std::string cell(double v) { return std::isnan(v) ? "" : nlohmann::json(v).dump(); }

std::string cell(long v) { return std::to_string(v); }

std::string with_unit(const std::string& header, const std::string& unit) { return header + " [" + unit + "]"; }

void append_item(std::string& out, const std::string& sep, const std::string& item) {
  if (!out.empty()) out += sep;
  out += item;
}

}  // namespace wetgran::report
