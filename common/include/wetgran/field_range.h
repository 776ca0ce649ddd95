// The allowed range of a numeric value, and how ranges and limits print numbers.
#pragma once

#include <string>

namespace wetgran {

// Either end open or closed. text() is how errors and docs print it.
struct FieldRange {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const;  // false for NaN and infinities
  std::string text() const;       // e.g. "[0.05, 0.9]", "(0, 1e6]"
};

// %.<digits>g without the exponent's plus sign and leading zeros, as the docs write numbers ("1e6",
// "2.5e-3").
std::string format_number(double v, int digits = 6);

}  // namespace wetgran
