#include "wetgran/field_range.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "wetgran/validation_error.h"

namespace wetgran {

ValidationError::ValidationError(std::string field, std::string message, std::string allowed)
    : std::runtime_error(field + ": " + message + (allowed.empty() ? "" : " (allowed: " + allowed + ")")),
      field_(std::move(field)),
      allowed_(std::move(allowed)),
      detail_(message) {}

std::string format_number(double v, int digits) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  std::string t = buf;  // "1e+06" -> "1e6", "1e-05" -> "1e-5"
  const auto e = t.find('e');
  if (e == std::string::npos) return t;
  std::string exp = t.substr(e + 1);
  const bool neg = exp[0] == '-';
  if (exp[0] == '+' || exp[0] == '-') exp.erase(0, 1);
  exp.erase(0, std::min(exp.find_first_not_of('0'), exp.size() - 1));
  return t.substr(0, e + 1) + (neg ? "-" : "") + exp;
}

bool FieldRange::contains(double v) const {
  return std::isfinite(v) && (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
}

std::string FieldRange::text() const {
  std::string t = lo_open ? "(" : "[";  // appended piece by piece: GCC 12 warns (-Wrestrict) on the + chain
  t += format_number(lo);
  t += ", ";
  t += format_number(hi);
  t += hi_open ? ")" : "]";
  return t;
}

}  // namespace wetgran
