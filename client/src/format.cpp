#include "format.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace wgclient {

std::string percent(double fraction) {
  if (!std::isfinite(fraction)) return "-";
  char buf[16];
  std::snprintf(buf, sizeof buf, "%d%%", static_cast<int>(std::floor(std::clamp(fraction, 0.0, 1.0) * 100 + 1e-9)));
  return buf;
}

std::optional<double> number_at(const nlohmann::json& j, const char* key) {
  if (!j.is_object()) return std::nullopt;
  auto it = j.find(key);
  if (it == j.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

}  // namespace wgclient
