#include "wetgran/report/paper_reference.h"

#include <cmath>

namespace wetgran::report {

std::optional<PaperReference> paper_reference(double phi, double eps, double L) {
  const auto near = [](double a, double b) { return std::abs(a - b) < 1e-9; };
  if (near(phi, 0.78) && near(eps, 0.05) && near(L, 20))
    return PaperReference{{0.095, 27}, {0.097, 27}, {0.09, 6}, 1.95, 0.094};
  return std::nullopt;
}

std::optional<PaperFit> paper_component(const PaperReference& r, const std::string& c) {
  if (c == "xx") return r.xx;
  if (c == "yy") return r.yy;
  if (c == "xy" || c == "yx") return r.xy;
  return std::nullopt;
}

}  // namespace wetgran::report
