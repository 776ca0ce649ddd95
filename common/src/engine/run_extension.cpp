#include "wetgran/run_extension.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "wetgran/parameters/run_parameters.h"
#include "wetgran/validation_error.h"

namespace wetgran {
namespace {

// How far (strain - parent.strain) / h may be from a whole number of spacings, relative to it.
constexpr double kSpacingTolerance = 1e-9;

double spacing(const RunSpec& s) { return (s.strain - s.strain_skip) / (s.snapshots - 1); }
// 15 significant digits: 0.8, not 0.7999999999999999 (a value read back is within the tolerance).
std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.15g", v);
  return buf;
}

}  // namespace

const char* run_length_name(const RunSpec& spec) { return spec.protocol == Protocol::Cosine ? "time" : "strain"; }

RunSpec extended_run(const RunSpec& parent, double strain) {
  const char* length = run_length_name(parent);
  if (parent.snapshots < 2)
    throw ValidationError("snapshots",
                          "the run has a single snapshot, so no snapshot spacing for an extension to keep",
                          "runs with snapshots >= 2 can be extended");
  const double h = spacing(parent);
  const double k = (strain - parent.strain) / h;
  const double whole = std::round(k);
  if (!std::isfinite(k) || whole < 1 || std::abs(k - whole) > kSpacingTolerance * whole) {
    const double below = std::max(1.0, std::floor(k)), above = below + 1;
    const std::string allowed = number(parent.strain + below * h) + " or " + number(parent.strain + above * h) +
                                " (the run's " + length + " + k x " + number(h) + ", k = 1, 2, ...)";
    throw ValidationError(length,
                          "value " + number(strain) + " is not a whole number k >= 1 of snapshot spacings " +
                              number(h) + " beyond the run's " + length + " " + number(parent.strain),
                          allowed);
  }
  RunSpec child = parent;
  child.strain = strain;
  child.snapshots = parent.snapshots + static_cast<int>(std::min(whole, 1e9));
  child.validate();
  return child;
}

std::string extension_mismatch(const RunSpec& parent, const RunSpec& child) {
  RunSpec same = child;
  same.strain = parent.strain;
  same.snapshots = parent.snapshots;
  if (canonical_string(same) != canonical_string(parent))
    return "it differs from the parent in another parameter than its length and snapshot count";
  const std::string length = run_length_name(parent);
  if (!(child.strain > parent.strain)) return "its " + length + " is not longer than the parent's";
  if (parent.snapshots < 2 || child.snapshots <= parent.snapshots) return "it adds no snapshots to the parent's";
  const int k = child.snapshots - parent.snapshots;
  const double expected = parent.strain + k * spacing(parent);
  if (std::abs(child.strain - expected) > kSpacingTolerance * std::abs(child.strain - parent.strain))
    return "its " + length + " is not the parent's plus " + std::to_string(k) + " snapshot spacings";
  return {};
}

}  // namespace wetgran
