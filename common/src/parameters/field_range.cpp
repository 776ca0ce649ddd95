#include "wetgran/field_range.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "wetgran/support/printable_text.h"
#include "wetgran/validation_error.h"

namespace wetgran {

ValidationError::ValidationError(std::string field, std::string message, std::string allowed)
    : std::runtime_error(
          support::printable_text(field + ": " + message + (allowed.empty() ? "" : " (allowed: " + allowed + ")"))),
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

namespace {

// The sign of u - d, exactly, for a finite d.
int compare(std::uint64_t u, double d) {
  if (d < 0) return 1;
  if (d >= 18446744073709551616.0) return -1;  // 2^64
  const double whole = std::floor(d);
  const auto w = static_cast<std::uint64_t>(whole);
  if (u != w) return u < w ? -1 : 1;
  return whole == d ? 0 : -1;
}

int compare(std::int64_t i, double d) {
  if (i >= 0) return compare(static_cast<std::uint64_t>(i), d);
  if (d >= 0) return -1;
  return -compare(static_cast<std::uint64_t>(-(i + 1)) + 1, -d);  // |i|, also for the most negative int64
}

template <class Int>
bool integer_in(const FieldRange& r, Int v) {
  if (!std::isfinite(r.lo) || !std::isfinite(r.hi)) return false;
  const int lo = compare(v, r.lo), hi = compare(v, r.hi);
  return (r.lo_open ? lo > 0 : lo >= 0) && (r.hi_open ? hi < 0 : hi <= 0);
}

}  // namespace

bool FieldRange::contains_integer(std::int64_t v) const { return integer_in(*this, v); }
bool FieldRange::contains_integer(std::uint64_t v) const { return integer_in(*this, v); }

std::string FieldRange::text() const {
  std::string t = lo_open ? "(" : "[";  // appended piece by piece: GCC 12 warns (-Wrestrict) on the + chain
  t += format_number(lo);
  t += ", ";
  t += format_number(hi);
  t += hi_open ? ")" : "]";
  return t;
}

}  // namespace wetgran
