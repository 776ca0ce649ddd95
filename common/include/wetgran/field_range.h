// The allowed range of a numeric value, and how ranges and limits print numbers.
#pragma once

#include <cstdint>
#include <string>

namespace wetgran {

// Either end open or closed. text() is how errors and docs print it.
struct FieldRange {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const;  // false for NaN and infinities
  // The same for an integer, compared exactly: 2^53 + 1 is not in [0, 2^53], although as a double it is 2^53.
  bool contains_integer(std::int64_t v) const;
  bool contains_integer(std::uint64_t v) const;
  std::string text() const;       // e.g. "[0.05, 0.9]", "(0, 1e6]"
};

// %.<digits>g without the exponent's plus sign and leading zeros, as the docs write numbers ("1e6",
// "2.5e-3").
std::string format_number(double v, int digits = 6);

}  // namespace wetgran
