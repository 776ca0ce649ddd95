#include "wetgran/run/run_extension.h"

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

const char* run_length_name(const RunSpec& spec) { return wetgran::run_length_name(spec.protocol); }

RunSpec extended_run(const RunSpec& parent, double strain) {
  const char* length = run_length_name(parent);
  if (parent.snapshots < 2)
    throw ValidationError("snapshots",
                          "the run has a single snapshot, so no snapshot spacing for an extension to keep",
                          "runs with snapshots >= 2 can be extended");
  const double h = spacing(parent);
  const double k = (strain - parent.strain) / h;
  const double whole = std::round(k);  // spacings added
  // The most spacings the child's own ranges leave room for: its length and its snapshot count.
  const Parameter& length_parameter = run_parameter(length);
  const double longest = length_parameter.range.hi;
  const double k_max_length = std::floor((longest - parent.strain) / h * (1 + kSpacingTolerance));
  const double k_max_snapshots = run_parameter("snapshots").range.hi - parent.snapshots;
  const double k_max = std::min(k_max_length, k_max_snapshots);
  if (k_max < 1)
    throw ValidationError(length,
                          "the run cannot be extended: one more snapshot spacing " + number(h) + " beyond its " +
                              length + " " + number(parent.strain) + " exceeds the " + length + " range " +
                              length_parameter.allowed() + " or the snapshot count's " +
                              run_parameter("snapshots").allowed(),
                          "no " + std::string(length) + " for this run");
  if (k > k_max + 0.5) {  // also a length too large for k to be represented (inf)
    const std::string allowed = number(parent.strain + h) + " to " + number(parent.strain + k_max * h) +
                                " in steps of " + number(h) + " (the run's " + length + " + k x " + number(h) +
                                ", k = 1 .. " + number(k_max) + ")";
    // The field is the range that binds: the run length's or the snapshot count's.
    throw ValidationError(k_max_snapshots < k_max_length ? "snapshots" : length,
                          std::string(length) + " " + number(strain) +
                              " is beyond the longest extension of this run, " + number(parent.strain + k_max * h) +
                              " (" + length + " " + length_parameter.allowed() + ", snapshots " +
                              run_parameter("snapshots").allowed() + ")",
                          allowed);
  }
  if (!(strain > parent.strain))
    throw ValidationError(length,
                          "value " + number(strain) + " is not longer than the run's " + length + " " +
                              number(parent.strain),
                          number(parent.strain + h) + " to " + number(parent.strain + k_max * h));
  // Off the parent's grid: the nearest whole number of spacings (at least one) gives the snapshot count, and
  // the snapshots are respaced evenly up to `strain` (extension_note).
  RunSpec child = parent;
  child.strain = strain;
  child.snapshots = parent.snapshots + static_cast<int>(std::min(std::max(whole, 1.0), 1e9));
  child.validate();
  return child;
}

std::string extension_note(const RunSpec& parent, const RunSpec& child) {
  if (extension_mismatch(parent, child).empty()) return {};
  const std::string length = run_length_name(parent);
  return length + " " + number(child.strain) + " is not the run's " + length + " " + number(parent.strain) +
         " plus a whole number of its snapshot spacing " + number(spacing(parent)) + ": the longer run has " +
         std::to_string(child.snapshots) + " snapshots at spacing " + number(spacing(child)) +
         " and is computed from the start (the run's snapshots are not on its schedule)";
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
