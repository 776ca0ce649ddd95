#include "format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace wgclient {

std::string sig(double v, int digits) {
  if (!std::isfinite(v)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

std::string sig(const nlohmann::json& v, int digits) { return v.is_number() ? sig(v.get<double>(), digits) : "-"; }

std::string value_err(double value, double err) {
  if (!std::isfinite(value)) return "-";
  if (!std::isfinite(err) || err <= 0) return sig(value) + (err == 0 ? " ± 0" : "");
  // Decimal place of the error's second significant digit.
  const int place = 1 - static_cast<int>(std::floor(std::log10(err)));
  char buf[96];
  if (place > 0 && place <= 15) {
    std::snprintf(buf, sizeof buf, "%.*f ± %.*f", place, value, place, err);
  } else {
    std::snprintf(buf, sizeof buf, "%.3g ± %.2g", value, err);
  }
  return buf;
}

std::string value_err(const nlohmann::json& value, const nlohmann::json& err) {
  if (!value.is_number()) return "-";
  return value_err(value.get<double>(), err.is_number() ? err.get<double>() : NAN);
}

std::string duration(double s) {
  if (!std::isfinite(s) || s < 0) return "-";
  char buf[64];
  if (s < 0.1) std::snprintf(buf, sizeof buf, "%.0fms", s * 1000);
  else if (s < 10) std::snprintf(buf, sizeof buf, "%.1fs", s);
  else if (s < 60) std::snprintf(buf, sizeof buf, "%.0fs", s);
  else if (s < 3600) std::snprintf(buf, sizeof buf, "%dm%02ds", static_cast<int>(s / 60), static_cast<int>(s) % 60);
  else if (s < 86400)
    std::snprintf(buf, sizeof buf, "%dh%02dm", static_cast<int>(s / 3600), static_cast<int>(s / 60) % 60);
  else std::snprintf(buf, sizeof buf, "%dd%02dh", static_cast<int>(s / 86400), static_cast<int>(s / 3600) % 24);
  return buf;
}

std::string duration(const nlohmann::json& seconds) {
  return seconds.is_number() ? duration(seconds.get<double>()) : "-";
}

std::string percent(double fraction) {
  if (!std::isfinite(fraction)) return "-";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%d%%", static_cast<int>(std::floor(std::clamp(fraction, 0.0, 1.0) * 100 + 1e-9)));
  return buf;
}

std::string cell(const nlohmann::json& v) {
  if (v.is_null()) return "";
  if (v.is_string()) return v.get<std::string>();
  return v.dump();
}

void append_item(std::string& out, const std::string& sep, const std::string& item) {
  if (!out.empty()) out += sep;
  out += item;
}

std::optional<double> number_at(const nlohmann::json& j, const char* key) {
  if (!j.is_object()) return std::nullopt;
  auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

}  // namespace wgclient
