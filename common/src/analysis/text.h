// Numbers in messages: short (%g), so an error reads "shear rate 0.05", not "0.050000".
#pragma once

#include <cstdio>
#include <string>

namespace wetgran::analysis::text {

inline std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace wetgran::analysis::text
